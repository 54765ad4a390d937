#include "stats/samples_csv.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <deque>
#include <numeric>
#include <unordered_map>

#include "io/gltf_guard.h"

namespace tsk::stats {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// The whole file in one buffer: one read, then every field is a view into it. The project's
// regular-file reader: a FIFO or device is refused (tsk::FileError) instead of blocking, the size is
// known before reading, and the file is remembered as an input.
std::string read_whole_file(const std::string& path) {
  return read_regular_file(path, path + ": cannot open the file (it does not exist); give the path of a CSV file");
}

// Splits the text into records of fields, one record per call. Views stay valid until the next call
// (quoted fields with doubled quotes are unescaped into per-slot storage that is reused).
class RecordReader {
 public:
  RecordReader(std::string_view text, const std::string& path) : t_(text), path_(path) {}

  // The next record that is not a blank line; false at the end of the text.
  bool next() {
    const std::size_t n = t_.size();
    while (pos_ < n) {
      record_line_ = line_;
      fields_.clear();
      bool blank = true;
      std::size_t p = pos_;
      for (std::size_t slot = 0;; ++slot) {
        while (p < n && is_blank(t_[p])) ++p;
        if (p < n && t_[p] == '"') {
          blank = false;
          const std::size_t start = ++p;
          bool doubled = false;
          for (;;) {
            if (p >= n) throw Error(path_ + ": line " + std::to_string(record_line_) + ": a quoted field is never closed");
            if (t_[p] == '"') {
              if (p + 1 < n && t_[p + 1] == '"') {
                doubled = true;
                p += 2;
                continue;
              }
              break;
            }
            if (t_[p] == '\n') ++line_;
            ++p;
          }
          std::string_view raw = t_.substr(start, p - start);
          ++p;  // the closing quote
          if (doubled) {
            while (unescaped_.size() <= slot) unescaped_.emplace_back();
            std::string& s = unescaped_[slot];
            s.clear();
            for (std::size_t k = 0; k < raw.size(); ++k) {
              s.push_back(raw[k]);
              if (raw[k] == '"') ++k;  // skip the second quote of the pair
            }
            raw = s;
          }
          fields_.push_back(raw);
          while (p < n && is_blank(t_[p])) ++p;
          if (p < n && t_[p] != ',' && t_[p] != '\n' && t_[p] != '\r')
            throw Error(path_ + ": line " + std::to_string(line_) + ": unexpected text after a closing quote");
        } else {
          const std::size_t start = p;
          while (p < n && t_[p] != ',' && t_[p] != '\n' && t_[p] != '\r') ++p;
          const std::string_view field = trim(t_.substr(start, p - start));
          if (!field.empty()) blank = false;
          fields_.push_back(field);
        }
        if (p < n && t_[p] == ',') {
          blank = false;
          ++p;
          continue;
        }
        // End of the record: \n, \r\n, a lone \r, or the end of the text.
        if (p < n && t_[p] == '\r') {
          ++p;
          if (p < n && t_[p] == '\n') ++p;
          ++line_;
        } else if (p < n && t_[p] == '\n') {
          ++p;
          ++line_;
        }
        break;
      }
      pos_ = p;
      if (!blank) return true;
    }
    return false;
  }

  const std::vector<std::string_view>& fields() const { return fields_; }
  std::size_t line() const { return record_line_; }

 private:
  std::string_view t_;
  const std::string& path_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t record_line_ = 1;
  std::vector<std::string_view> fields_;
  std::deque<std::string> unescaped_;  // a deque: growing it never moves the strings views point into
};

// Maps level names to dense ids in order of first appearance; no allocation for names seen before.
class LevelInterner {
 public:
  std::uint32_t id(std::string_view name) {
    if (last_ < names_.size() && names_[last_] == name) return last_;  // runs of one level are common
    const auto it = ids_.find(name);
    if (it != ids_.end()) return last_ = it->second;
    names_.emplace_back(name);
    last_ = std::uint32_t(names_.size() - 1);
    ids_.emplace(names_.back(), last_);
    return last_;
  }
  std::vector<std::string> names() const { return {names_.begin(), names_.end()}; }

 private:
  std::deque<std::string> names_;  // stable storage for the map's keys
  std::unordered_map<std::string_view, std::uint32_t> ids_;
  std::uint32_t last_ = 0;
};

std::string column_list(const std::vector<std::string>& header) {
  std::string s;
  for (std::size_t k = 0; k < header.size(); ++k) s += (k ? ", '" : "'") + header[k] + "'";
  return s;
}

std::size_t find_column(const std::string& path, const std::vector<std::string>& header, const std::string& name) {
  const auto n = std::count(header.begin(), header.end(), name);
  if (n == 0) throw Error(path + ": line 1: no column named '" + name + "' in the header (columns: " + column_list(header) + ")");
  if (n > 1) throw Error(path + ": line 1: the header has " + std::to_string(n) + " columns named '" + name + "'");
  return std::size_t(std::find(header.begin(), header.end(), name) - header.begin());
}

// Puts a factor's levels in natural order and rewrites its row indices to match.
void sort_levels(LevelColumn& col, const std::vector<std::string>& first_seen) {
  const std::vector<std::size_t> order = natural_order(first_seen);
  std::vector<std::uint32_t> rank(order.size());
  col.levels.resize(order.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    rank[order[r]] = std::uint32_t(r);
    col.levels[r] = first_seen[order[r]];
  }
  for (std::uint32_t& k : col.index) k = rank[k];
}

}  // namespace

bool parse_number(std::string_view text, double& out) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return false;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

std::vector<std::size_t> natural_order(const std::vector<std::string>& levels) {
  std::vector<std::size_t> order(levels.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::vector<double> num(levels.size());
  bool numeric = true;
  for (std::size_t k = 0; k < levels.size() && numeric; ++k) numeric = parse_number(levels[k], num[k]);
  if (numeric) {
    std::sort(order.begin(), order.end(),
              [&](std::size_t x, std::size_t y) { return num[x] != num[y] ? num[x] < num[y] : levels[x] < levels[y]; });
  } else {
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return levels[x] < levels[y]; });
  }
  return order;
}

namespace {

// The reader of both entry points: `channel_rows` non-null splits by a first column named "channel"
// (its per-row ids and names in order of first appearance go there; left empty for other files).
TwoWaySamples read_layout(const std::string& path, const ColumnChoice& choice, std::vector<std::uint32_t>* channel_rows,
                          std::vector<std::string>* channel_names) {
  const std::string text = read_whole_file(path);
  std::string_view body = text;
  if (body.substr(0, 3) == "\xEF\xBB\xBF") body.remove_prefix(3);  // UTF-8 byte-order mark
  RecordReader reader(body, path);
  if (!reader.next()) throw Error(path + ": the file is empty; expected a header row naming the columns, then one row per sample");
  if (reader.line() != 1) throw Error(path + ": line 1 is blank; the first line must be the header row naming the columns");
  const std::vector<std::string> header(reader.fields().begin(), reader.fields().end());
  double unused;
  if (std::all_of(header.begin(), header.end(), [&](const std::string& h) { return parse_number(h, unused); }))
    throw Error(path +
                ": line 1 looks like data, not a header (every field is a number); add a header row "
                "naming the columns");

  const bool default_factors = choice.factor_a.empty() && choice.factor_b.empty();
  if (!default_factors && (choice.factor_a.empty() || choice.factor_b.empty())) throw Error(path + ": name both factor columns or neither");
  const bool by_channel = channel_rows && header.front() == "channel";
  const std::size_t first = by_channel ? 1 : 0;  // the default factors follow the channel column
  if (header.size() < 3 + first && (default_factors || choice.value.empty()))
    throw Error(path + ": line 1: the header has " + std::to_string(header.size()) + " column(s); expected " +
                (by_channel ? "the channel column, " : "") + "two factor columns and a value column");
  const std::size_t ca = default_factors ? first : find_column(path, header, choice.factor_a);
  const std::size_t cb = default_factors ? first + 1 : find_column(path, header, choice.factor_b);
  const std::size_t cv = choice.value.empty() ? header.size() - 1 : find_column(path, header, choice.value);
  if (by_channel && (ca == 0 || cb == 0 || cv == 0))
    throw Error(path + ": line 1: column 'channel' names the channel each row belongs to; it cannot be a factor or the value column");
  if (ca == cb || ca == cv || cb == cv)
    throw Error(path + ": the two factor columns and the value column must be three different columns (got '" + header[ca] + "', '" +
                header[cb] + "', '" + header[cv] + "')");
  if (header[ca] == header[cb]) throw Error(path + ": line 1: both factor columns are named '" + header[ca] + "'; rename one");
  if (header[cv].empty() || header[ca].empty() || header[cb].empty())
    throw Error(path + ": line 1: the factor and value columns need non-empty names");
  double as_number;
  if (parse_number(header[cv], as_number))
    throw Error(path + ": line 1: the value column's header '" + header[cv] +
                "' is a number; the first line must be a header row naming the columns");

  TwoWaySamples s;
  s.a.name = header[ca];
  s.b.name = header[cb];
  s.value_name = header[cv];
  const std::size_t rows_hint = std::size_t(std::count(body.begin(), body.end(), '\n'));
  s.a.index.reserve(rows_hint);
  s.b.index.reserve(rows_hint);
  s.value.reserve(rows_hint);
  LevelInterner levels_a, levels_b, channels;
  while (reader.next()) {
    const std::vector<std::string_view>& f = reader.fields();
    if (f.size() != header.size())
      throw Error(path + ": line " + std::to_string(reader.line()) + ": " + std::to_string(f.size()) + " fields, but the header has " +
                  std::to_string(header.size()));
    for (const std::size_t c : {ca, cb})
      if (f[c].empty())
        throw Error(path + ": line " + std::to_string(reader.line()) + ", column '" + header[c] + "': the factor level is empty");
    double v;
    if (!parse_number(f[cv], v))
      throw Error(path + ": line " + std::to_string(reader.line()) + ", column '" + header[cv] + "': " +
                  (trim(f[cv]).empty() ? std::string("the value is empty") : "'" + std::string(f[cv]) + "' is not a finite number"));
    if (by_channel) {
      if (f[0].empty()) throw Error(path + ": line " + std::to_string(reader.line()) + ", column 'channel': the channel name is empty");
      channel_rows->push_back(channels.id(f[0]));
    }
    s.a.index.push_back(levels_a.id(f[ca]));
    s.b.index.push_back(levels_b.id(f[cb]));
    s.value.push_back(v);
  }
  if (s.value.empty()) throw Error(path + ": no data rows below the header");
  sort_levels(s.a, levels_a.names());
  sort_levels(s.b, levels_b.names());
  if (by_channel) *channel_names = channels.names();
  return s;
}

// The rows of channel `c` of `all`, with only the levels they hold (in `all`'s order).
TwoWaySamples channel_subset(const TwoWaySamples& all, const std::vector<std::uint32_t>& channel_rows, std::uint32_t c) {
  TwoWaySamples s;
  s.a.name = all.a.name;
  s.b.name = all.b.name;
  s.value_name = all.value_name;
  std::vector<std::int64_t> new_a(all.a.levels.size(), -1), new_b(all.b.levels.size(), -1);
  for (std::size_t r = 0; r < all.value.size(); ++r)
    if (channel_rows[r] == c) new_a[all.a.index[r]] = new_b[all.b.index[r]] = 0;
  for (std::size_t l = 0; l < new_a.size(); ++l)
    if (new_a[l] == 0) {
      new_a[l] = static_cast<std::int64_t>(s.a.levels.size());
      s.a.levels.push_back(all.a.levels[l]);
    }
  for (std::size_t l = 0; l < new_b.size(); ++l)
    if (new_b[l] == 0) {
      new_b[l] = static_cast<std::int64_t>(s.b.levels.size());
      s.b.levels.push_back(all.b.levels[l]);
    }
  for (std::size_t r = 0; r < all.value.size(); ++r)
    if (channel_rows[r] == c) {
      s.a.index.push_back(static_cast<std::uint32_t>(new_a[all.a.index[r]]));
      s.b.index.push_back(static_cast<std::uint32_t>(new_b[all.b.index[r]]));
      s.value.push_back(all.value[r]);
    }
  return s;
}

}  // namespace

TwoWaySamples read_two_way_csv(const std::string& path, const ColumnChoice& choice) { return read_layout(path, choice, nullptr, nullptr); }

std::vector<ChannelSamples> read_channel_two_way_csv(const std::string& path, const ColumnChoice& choice) {
  std::vector<std::uint32_t> rows;
  std::vector<std::string> names;
  TwoWaySamples all = read_layout(path, choice, &rows, &names);
  std::vector<ChannelSamples> out;
  if (names.empty()) {
    out.push_back({"", std::move(all)});
    return out;
  }
  for (std::size_t c = 0; c < names.size(); ++c) out.push_back({names[c], channel_subset(all, rows, static_cast<std::uint32_t>(c))});
  return out;
}

}  // namespace tsk::stats
