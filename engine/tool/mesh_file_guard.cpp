// Header counts of OFF and PLY files against the file's size (see mesh_file_guard.hpp).
#include "tool/mesh_file_guard.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace dem {
namespace {

// Enough for any header: PLY headers are a few hundred bytes, OFF's counts come first.
constexpr std::size_t kHeaderBytes = 1 << 16;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// The leading decimal digits of a token as assimp's strtoul10 reads them, but without its
// 32-bit wrap-around: a count too long for 64 bits is reported as the largest value.
std::optional<uint64_t> leadingCount(const std::string& token) {
  if (token.empty() || !std::isdigit(static_cast<unsigned char>(token[0]))) return std::nullopt;
  uint64_t v = 0;
  for (char c : token) {
    if (!std::isdigit(static_cast<unsigned char>(c))) break;
    const uint64_t d = uint64_t(c - '0');
    if (v > (UINT64_MAX - d) / 10) return UINT64_MAX;
    v = v * 10 + d;
  }
  return v;
}

std::string tooMany(const std::string& path, const std::string& format, const std::string& what,
                    uint64_t count, uint64_t bytes) {
  return path + ": the " + format + " header declares " + std::to_string(count) + " " + what +
         " but the file has only " + std::to_string(bytes) +
         " bytes; expected counts that fit the file (a corrupt or truncated header)";
}

// Whitespace-separated tokens of the header text, '#' comment lines left out.
std::vector<std::string> offTokens(const std::string& text) {
  std::vector<std::string> tokens;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line) && tokens.size() < 8) {
    std::istringstream words(line);
    std::string w;
    if (!(words >> w) || w[0] == '#') continue;
    do tokens.push_back(w);
    while (tokens.size() < 8 && words >> w);
  }
  return tokens;
}

// The OFF keyword with its optional prefixes ([ST][C][N][4][n]OFF), as assimp accepts it;
// returns how many characters it takes, 0 when the token does not start with it.
std::size_t offKeywordLength(const std::string& t) {
  std::size_t i = 0;
  if (t.compare(i, 2, "ST") == 0) i += 2;
  for (char c : {'C', 'N', '4', 'n'})
    if (i < t.size() && t[i] == c) ++i;
  return t.compare(i, 3, "OFF") == 0 ? i + 3 : 0;
}

std::optional<std::string> checkOff(const std::string& path, const std::string& text,
                                    uint64_t bytes) {
  std::vector<std::string> tokens = offTokens(text);
  if (tokens.empty()) return std::nullopt;
  bool dimensionFirst = false;  // nOFF: the dimension comes before the counts
  if (const std::size_t k = offKeywordLength(tokens[0])) {
    dimensionFirst = k >= 4 && tokens[0][k - 4] == 'n';
    std::string rest = tokens[0].substr(k);
    tokens.erase(tokens.begin());
    if (!rest.empty()) tokens.insert(tokens.begin(), rest);
  }
  // every count below the file's size: each vertex and face takes a line, and the edges
  // (never listed) are about 1.5 faces
  static const char* kCounts[] = {"vertices", "faces", "edges"};
  static const char* kCountsN[] = {"dimensions", "vertices", "faces"};
  const char* const* what = dimensionFirst ? kCountsN : kCounts;
  for (std::size_t i = 0; i < 3 && i < tokens.size(); ++i) {
    const std::optional<uint64_t> n = leadingCount(tokens[i]);
    if (!n) break;
    if (*n > bytes) return tooMany(path, "OFF", what[i], *n, bytes);
  }
  return std::nullopt;
}

// A PLY header's lines split the way assimp reads them: tokens separated by spaces and tabs
// only (a vertical tab or form feed is part of a token), lines by '\n', a '\r' dropped.
std::vector<std::string> plyTokens(const std::string& line) {
  std::vector<std::string> t;
  std::string w;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == '\r') {
      if (!w.empty()) t.push_back(w);
      w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty()) t.push_back(w);
  return t;
}

std::optional<std::string> checkPly(const std::string& path, const std::string& text,
                                    uint64_t bytes) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const std::vector<std::string> t = plyTokens(line);
    if (t.empty()) continue;
    // exactly this word, as assimp matches it: "end_header\v..." is not the end
    if (t[0] == "end_header") return std::nullopt;
    if (lower(t[0]) != "element" || t.size() < 3) continue;
    const std::optional<uint64_t> n = leadingCount(t[2]);
    if (n && *n > bytes) return tooMany(path, "PLY", "'" + t[1] + "' elements", *n, bytes);
  }
  // assimp 5.2 reads a PLY header without its end line forever (found by the fuzzer)
  return path + ": the PLY header has no 'end_header' line in its first " +
         std::to_string(kHeaderBytes) + " bytes; expected 'ply', the header, 'end_header', data";
}

}  // namespace

std::optional<std::string> declaredCountsExceedFile(const std::string& path) {
  std::error_code ec;
  const uint64_t bytes = std::filesystem::file_size(path, ec);
  if (ec) return std::nullopt;  // the loader reports unreadable files itself
  std::ifstream in(path, std::ios::binary);
  std::string text(std::min<uint64_t>(bytes, kHeaderBytes), '\0');
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  if (lower(text.substr(0, 3)) == "ply") return checkPly(path, text, bytes);
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  std::vector<std::string> first = offTokens(text.substr(0, 256));
  if (ext == ".off" || (!first.empty() && offKeywordLength(first[0]) > 0))
    return checkOff(path, text, bytes);
  return std::nullopt;
}

}  // namespace dem
