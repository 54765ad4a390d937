// Reading a two-way layout (two factor columns and one numeric value column) from a CSV file with a
// header row. Fields are separated by commas; RFC 4180 quoting ("a,b", "say ""hi""") is understood;
// spaces around fields, CRLF line ends, a UTF-8 byte-order mark and blank lines are tolerated.
// (The layout types and read_two_way_csv are public: <torqueskin/stats.h>.)
#pragma once
#include <torqueskin/stats.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tsk::stats {
// A finite decimal number filling the whole field (surrounding blanks and a leading '+' allowed).
bool parse_number(std::string_view text, double& out);

// The natural order of level names: numeric (ties by text) when every name is a number, otherwise
// byte-wise lexicographic. Returns the permutation: result[r] = index of the r-th level.
std::vector<std::size_t> natural_order(const std::vector<std::string>& levels);

}  // namespace tsk::stats
