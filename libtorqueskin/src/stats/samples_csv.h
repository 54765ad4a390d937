// Reading a two-way layout (two factor columns and one numeric value column) from a CSV file with a
// header row. Fields are separated by commas; RFC 4180 quoting ("a,b", "say ""hi""") is understood;
// spaces around fields, CRLF line ends, a UTF-8 byte-order mark and blank lines are tolerated.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tsk::stats {

// A factor column: its header name, its distinct level names in natural order, and per data row
// the index of that row's level.
struct LevelColumn {
  std::string name;
  std::vector<std::string> levels;
  std::vector<std::uint32_t> index;
};

struct TwoWaySamples {
  LevelColumn a;
  LevelColumn b;
  std::string value_name;
  std::vector<double> value;
};

// Which columns to use, by header name; an empty name takes the default (A, B = the first two
// columns, value = the last one).
struct ColumnChoice {
  std::string factor_a;
  std::string factor_b;
  std::string value;
};

// Throws tsk::Error whose message starts with "<path>: " and names the line and column at fault:
// unreadable file, empty file or no header, unknown or ambiguous column, a row with the wrong number
// of fields, an empty factor field, a value that is not a finite number, no data rows.
TwoWaySamples read_two_way_csv(const std::string& path, const ColumnChoice& columns);

// A finite decimal number filling the whole field (surrounding blanks and a leading '+' allowed).
bool parse_number(std::string_view text, double& out);

// The natural order of level names: numeric (ties by text) when every name is a number, otherwise
// byte-wise lexicographic. Returns the permutation: result[r] = index of the r-th level.
std::vector<std::size_t> natural_order(const std::vector<std::string>& levels);

}  // namespace tsk::stats
