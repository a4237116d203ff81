// CSV rows, one reader and one writer for every table of the project
// (metrics.csv, poses.csv, events.csv, the sweep's results.csv and cells.csv,
// generations.csv): fields separated by commas; a field holding a comma, a
// quote, a newline or a carriage return is written in quotes, its quotes
// doubled (RFC 4180); a carriage return outside quotes is dropped when read.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace swarm::csv {

/// The fields of one line ("a,b," is three fields, "" one).
inline std::vector<std::string> split_row(std::string_view line) {
  std::vector<std::string> out;
  std::string cur;
  bool quote = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quote) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (ch == '"') {
        quote = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"') {
      quote = true;
    } else if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

/// One field as written: as it is, or quoted when it must be.
inline std::string field(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string out = "\"";
  for (char ch : v) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

}  // namespace swarm::csv
