#pragma once
// A study's CSV tables (study.csv) as text: header names and rows of fields, split at commas
// (the tables hold no quoted fields).
#include <string>
#include <vector>

namespace dem {

// the CSV of a study: header names and rows of text fields
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return int(i);
    return -1;
  }
};
inline std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back() += c;
  }
  return out;
}

}  // namespace dem
