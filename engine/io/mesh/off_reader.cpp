// OFF (Geomview): an optional keyword (OFF, with the prefixes C, N, ST that add per-vertex
// columns), the counts "vertices faces edges", one vertex per line (x y z first), one face
// per line ("k i_0 ... i_k-1", a colour may follow). '#' starts a comment. The homogeneous
// (4OFF) and n-dimensional (nOFF) variants are refused. See mesh_readers.hpp for why this is
// not assimp's reader.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>

#include "io/mesh/mesh_readers.hpp"

namespace dem {

namespace {

// The non-comment lines of the file, split into words, with their line numbers.
struct Lines {
  const std::string& b;
  std::size_t at = 0, lineNo = 0;
  bool next(std::vector<std::string>& w) {
    while (at < b.size()) {
      std::size_t end = b.find('\n', at);
      if (end == std::string::npos) end = b.size();
      std::size_t stop = std::min(end, b.find('#', at));
      w.clear();
      std::size_t i = at;
      while (i < stop) {
        while (i < stop && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
        const std::size_t s = i;
        while (i < stop && !std::isspace(static_cast<unsigned char>(b[i]))) ++i;
        if (i > s) w.push_back(b.substr(s, i - s));
      }
      at = end + 1;
      ++lineNo;
      if (!w.empty()) return true;
    }
    return false;
  }
};

bool number(const std::string& s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}
bool count(const std::string& s, uint64_t& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// The keyword's length when the word is one ([ST][C][N][4][n]OFF), else 0; sets the flags
// of the variants this reader refuses.
std::size_t keyword(const std::string& w, bool& homogeneous, bool& dimension) {
  std::size_t i = 0;
  if (w.compare(0, 2, "ST") == 0) i = 2;
  if (i < w.size() && w[i] == 'C') ++i;
  if (i < w.size() && w[i] == 'N') ++i;
  homogeneous = i < w.size() && w[i] == '4';
  if (homogeneous) ++i;
  dimension = i < w.size() && w[i] == 'n';
  if (dimension) ++i;
  return w.compare(i, std::string::npos, "OFF") == 0 ? i + 3 : 0;
}

}  // namespace

bool isOffFile(const std::string& path, const std::string& head) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".off") return true;
  std::vector<std::string> w;
  Lines l{head};
  bool h = false, d = false;
  return l.next(w) && keyword(w[0], h, d) > 0;
}

Result<RawMesh> readOff(const std::string& path, const std::string& bytes) {
  const uint64_t size = bytes.size();
  Lines lines{bytes};
  std::vector<std::string> w;
  auto lineError = [&](const std::string& why) {
    return Error{path + ": OFF line " + std::to_string(lines.lineNo) + ": " + why};
  };
  if (!lines.next(w)) return Error{path + ": the OFF file is empty; expected 'OFF' and the counts"};
  bool homogeneous = false, dimension = false;
  if (keyword(w[0], homogeneous, dimension) > 0) {
    if (homogeneous || dimension)
      return lineError("'" + w[0] + "' (homogeneous or n-dimensional OFF) is not supported; expected OFF, COFF, NOFF or STOFF");
    w.erase(w.begin());
    if (w.empty() && !lines.next(w)) return lineError("expected the counts 'vertices faces edges'");
  }
  uint64_t nv = 0, nf = 0;
  if (w.size() < 2 || !count(w[0], nv) || !count(w[1], nf))
    return lineError("expected the counts 'vertices faces edges' (non-negative integers)");
  // every vertex and face takes a line of the file
  for (auto [n, what] : {std::pair{nv, "vertices"}, std::pair{nf, "faces"}})
    if (n > size)
      return lineError("the header declares " + std::to_string(n) + " " + what +
                       " but the file has only " + std::to_string(size) +
                       " bytes; expected counts that fit the file (a corrupt or truncated header)");
  RawMesh out;
  out.vertices.reserve(std::size_t(std::min<uint64_t>(nv, size / 5)));  // "0 0 0" and a line end
  for (uint64_t i = 0; i < nv; ++i) {
    if (!lines.next(w)) return lineError("the file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    Vec3 p;
    if (w.size() < 3 || !number(w[0], p.x()) || !number(w[1], p.y()) || !number(w[2], p.z()))
      return lineError("expected a vertex 'x y z'");
    out.vertices.push_back(p);
  }
  for (uint64_t f = 0; f < nf; ++f) {
    if (!lines.next(w)) return lineError("the file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    uint64_t k = 0;
    if (!count(w[0], k)) return lineError("expected a face 'k i_0 ... i_k-1'");
    if (k == 0) return lineError("face " + std::to_string(f) + " has no vertices");
    if (k > w.size() - 1)
      return lineError("face " + std::to_string(f) + " declares " + std::to_string(k) +
                       " vertices but the line lists " + std::to_string(w.size() - 1));
    std::vector<int32_t> idx(static_cast<std::size_t>(k));
    for (uint64_t q = 0; q < k; ++q) {
      uint64_t v = 0;
      if (!count(w[1 + q], v) || v >= nv)
        return lineError("face " + std::to_string(f) + " refers to vertex '" + w[1 + q] +
                         "'; expected an index below " + std::to_string(nv));
      idx[q] = int32_t(v);
    }
    if (k < 3) {
      ++out.nonTriangles;
      continue;
    }
    for (std::size_t q = 1; q + 1 < idx.size(); ++q)  // a fan from the first vertex
      out.triangles.push_back({idx[0], idx[q], idx[q + 1]});
  }
  return out;
}

}  // namespace dem
