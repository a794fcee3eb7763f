// PLY (ascii, binary_little_endian, binary_big_endian): the vertex element's x, y, z and the
// face element's vertex_indices (or vertex_index) list; every other element and property is
// read past. See mesh_readers.hpp for why this is not assimp's reader.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "io/mesh/mesh_readers.hpp"

namespace dem {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

enum class Encoding { Ascii, LittleEndian, BigEndian };

struct ScalarType {
  int size = 0;  // bytes; 0: not a PLY type
  bool isFloat = false, isSigned = false;
};

ScalarType scalarType(const std::string& name) {
  const std::string t = lower(name);
  if (t == "char" || t == "int8") return {1, false, true};
  if (t == "uchar" || t == "uint8") return {1, false, false};
  if (t == "short" || t == "int16") return {2, false, true};
  if (t == "ushort" || t == "uint16") return {2, false, false};
  if (t == "int" || t == "int32") return {4, false, true};
  if (t == "uint" || t == "uint32") return {4, false, false};
  if (t == "float" || t == "float32") return {4, true, true};
  if (t == "double" || t == "float64") return {8, true, true};
  return {};
}

struct Property {
  std::string name;
  ScalarType value;  // the value, or a list's items
  ScalarType count;  // a list's count (size 0: a scalar property)
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> props;
};

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > b) w.push_back(line.substr(b, i - b));
  }
  return w;
}

// Reads values from the data section in the file's encoding.
class DataReader {
 public:
  DataReader(const std::string& bytes, std::size_t at, Encoding e) : b_(bytes), at_(at), enc_(e) {}
  std::size_t left() const { return b_.size() - at_; }

  // One value of type t; false at the end of the data or on text that is not a number.
  bool read(const ScalarType& t, double& v) {
    if (enc_ == Encoding::Ascii) {
      while (at_ < b_.size() && std::isspace(static_cast<unsigned char>(b_[at_]))) ++at_;
      const char* first = b_.data() + at_;
      const char* last = b_.data() + b_.size();
      const char* end = first;
      while (end < last && !std::isspace(static_cast<unsigned char>(*end))) ++end;
      if (end == first) return false;
      const auto r = std::from_chars(first, end, v);
      if (r.ec != std::errc() || r.ptr != end) return false;
      at_ = std::size_t(end - b_.data());
      return true;
    }
    if (left() < std::size_t(t.size)) return false;
    unsigned char raw[8];
    for (int k = 0; k < t.size; ++k)
      raw[enc_ == Encoding::LittleEndian ? k : t.size - 1 - k] =
          static_cast<unsigned char>(b_[at_ + std::size_t(k)]);
    at_ += std::size_t(t.size);
    uint64_t u = 0;
    for (int k = t.size - 1; k >= 0; --k) u = (u << 8) | raw[k];
    if (t.isFloat) {
      if (t.size == 4) {
        uint32_t w = uint32_t(u);
        float f;
        std::memcpy(&f, &w, 4);
        v = f;
      } else {
        std::memcpy(&v, &u, 8);
      }
    } else if (t.isSigned) {
      const int shift = 64 - 8 * t.size;
      v = double(int64_t(u << shift) >> shift);
    } else {
      v = double(u);
    }
    return true;
  }

 private:
  const std::string& b_;
  std::size_t at_;
  Encoding enc_;
};

}  // namespace

bool isPlyFile(const std::string& path, const std::string& head) {
  // by extension, and by the first three bytes whatever follows them: assimp would take
  // either to its PLY reader (which reads "ply\x10..." forever; the fuzzer's)
  std::string ext = std::filesystem::path(path).extension().string();
  return lower(ext) == ".ply" || lower(head.substr(0, 3)) == "ply";
}

Result<RawMesh> readPly(const std::string& path, const std::string& bytes) {
  const uint64_t size = bytes.size();
  // --- header, line by line
  std::vector<Element> elements;
  Encoding enc = Encoding::Ascii;
  bool haveFormat = false;
  std::size_t at = 0, lineNo = 0, dataStart = std::string::npos;
  auto lineError = [&](const std::string& why) {
    return Error{path + ": PLY line " + std::to_string(lineNo) + ": " + why};
  };
  while (at < bytes.size()) {
    std::size_t end = bytes.find('\n', at);
    if (end == std::string::npos) end = bytes.size();
    const std::vector<std::string> w = words(bytes.substr(at, end - at));
    at = end + 1;
    ++lineNo;
    if (lineNo == 1) {
      if (w.size() != 1 || lower(w[0]) != "ply") return lineError("expected 'ply'");
      continue;
    }
    if (w.empty()) continue;
    const std::string key = lower(w[0]);
    if (key == "end_header") {
      dataStart = std::min<std::size_t>(at, bytes.size());
      break;
    }
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (w.size() < 2) return lineError("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      const std::string f = lower(w[1]);
      if (f == "ascii") enc = Encoding::Ascii;
      else if (f == "binary_little_endian") enc = Encoding::LittleEndian;
      else if (f == "binary_big_endian") enc = Encoding::BigEndian;
      else return lineError("unknown format '" + w[1] + "'; expected ascii, binary_little_endian or binary_big_endian");
      haveFormat = true;
    } else if (key == "element") {
      uint64_t n = 0;
      const char* end = w.size() == 3 ? w[2].data() + w[2].size() : nullptr;
      if (!end || std::from_chars(w[2].data(), end, n) != std::from_chars_result{end, std::errc()})
        return lineError("expected 'element NAME COUNT'");
      // every instance of an element with properties takes at least a byte
      if (n > size)
        return lineError("the header declares " + std::to_string(n) + " '" + w[1] +
                         "' elements but the file has only " + std::to_string(size) +
                         " bytes; expected counts that fit the file (a corrupt or truncated header)");
      elements.push_back({w[1], n, {}});
    } else if (key == "property") {
      if (elements.empty()) return lineError("a property before any element");
      Property p;
      if (w.size() >= 2 && lower(w[1]) == "list") {
        if (w.size() != 5) return lineError("expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
        p.count = scalarType(w[2]);
        p.value = scalarType(w[3]);
        if (!p.count.size || p.count.isFloat)
          return lineError("list count type '" + w[2] + "'; expected an integer type (uchar, int, ...)");
        if (!p.value.size) return lineError("unknown list item type '" + w[3] + "'");
        p.name = w[4];
      } else {
        if (w.size() != 3) return lineError("expected 'property TYPE NAME'");
        p.value = scalarType(w[1]);
        if (!p.value.size) return lineError("unknown property type '" + w[1] + "'");
        p.name = w[2];
      }
      elements.back().props.push_back(p);
    } else {
      return lineError("unknown header keyword '" + w[0] + "'");
    }
  }
  if (dataStart == std::string::npos)
    return Error{path + ": the PLY header has no 'end_header' line; expected 'ply', the header, 'end_header', data"};
  if (!haveFormat) return Error{path + ": the PLY header has no 'format' line"};

  // --- data, element by element
  RawMesh out;
  DataReader r(bytes, dataStart, enc);
  bool sawVertices = false, sawFaces = false;
  std::vector<int64_t> poly;
  for (const Element& e : elements) {
    const bool isVertex = lower(e.name) == "vertex";
    const bool isFace = lower(e.name) == "face";
    int ix = -1, iy = -1, iz = -1, iFace = -1;
    for (std::size_t q = 0; q < e.props.size(); ++q) {
      const std::string n = lower(e.props[q].name);
      if (isVertex && !e.props[q].count.size) {
        if (n == "x") ix = int(q);
        if (n == "y") iy = int(q);
        if (n == "z") iz = int(q);
      }
      if (isFace && e.props[q].count.size && (n == "vertex_indices" || n == "vertex_index"))
        iFace = int(q);
    }
    if (isVertex && (ix < 0 || iy < 0 || iz < 0))
      return Error{path + ": PLY element 'vertex' has no x, y and z properties"};
    if (isFace && iFace < 0)
      return Error{path + ": PLY element 'face' has no vertex_indices list"};
    if (e.props.empty()) continue;  // no data to read
    if (isVertex) {
      sawVertices = true;
      out.vertices.reserve(std::size_t(std::min<uint64_t>(e.count, r.left() / 3)));  // x, y, z
    }
    if (isFace) sawFaces = true;
    const std::string where = "PLY '" + e.name + "' ";
    for (uint64_t i = 0; i < e.count; ++i) {
      Vec3 xyz = Vec3::Zero();
      for (std::size_t q = 0; q < e.props.size(); ++q) {
        const Property& p = e.props[q];
        double v = 0.0;
        auto truncated = [&] {
          return Error{path + ": " + where + std::to_string(i) + " of " + std::to_string(e.count) +
                       ": the data end early or are not numbers (property '" + p.name +
                       "'); expected the values the header declares"};
        };
        if (!p.count.size) {
          if (!r.read(p.value, v)) return truncated();
          if (int(q) == ix) xyz.x() = v;
          if (int(q) == iy) xyz.y() = v;
          if (int(q) == iz) xyz.z() = v;
          continue;
        }
        double c = 0.0;
        if (!r.read(p.count, c)) return truncated();
        // each item takes at least a byte: a count beyond the bytes left is corrupt data
        if (!(c >= 0.0) || c != std::floor(c) || c > double(r.left()))
          return Error{path + ": " + where + std::to_string(i) + " has a list of " +
                       std::to_string(c) + " items with " + std::to_string(r.left()) +
                       " bytes left in the file; expected list counts that fit the file (corrupt data)"};
        const int64_t n = int64_t(c);
        if (int(q) == iFace) poly.clear();
        for (int64_t k = 0; k < n; ++k) {
          if (!r.read(p.value, v)) return truncated();
          if (int(q) == iFace) {
            if (!(v >= 0.0) || v != std::floor(v) || v >= 2147483647.0)
              return Error{path + ": " + where + std::to_string(i) + " refers to vertex " +
                           std::to_string(v) + "; expected an index from 0"};
            poly.push_back(int64_t(v));
          }
        }
        if (int(q) == iFace) {
          if (poly.empty())
            return Error{path + ": " + where + std::to_string(i) + " has no vertices"};
          if (poly.size() < 3) {
            ++out.nonTriangles;
            continue;
          }
          for (std::size_t k = 1; k + 1 < poly.size(); ++k)  // a fan from the first vertex
            out.triangles.push_back({int32_t(poly[0]), int32_t(poly[k]), int32_t(poly[k + 1])});
        }
      }
      if (isVertex) out.vertices.push_back(xyz);
    }
  }
  if (!sawVertices) return Error{path + ": the PLY file has no vertex element with data"};
  if (!sawFaces) return Error{path + ": the PLY file has no face element (a point cloud?); expected a surface mesh"};
  return out;
}

}  // namespace dem
