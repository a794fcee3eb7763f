#include "output/vtu_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <type_traits>

#include "io/binary_io.hpp"

namespace dem::output {

namespace {

// one binary DataArray: its VTK type name, components and raw little-endian bytes
struct Array {
  std::string type, name;
  int components = 1;
  std::string bytes;
};

template <class T>
Array makeArray(const char* type, std::string name, int components, const std::vector<T>& v) {
  Array a{type, std::move(name), components, {}};
  a.bytes.assign(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  return a;
}

// VTK's binary block: a UInt64 byte count (header_type="UInt64"), then the data
std::string block(const Array& a) {
  std::string b;
  const uint64_t n = a.bytes.size();
  b.append(reinterpret_cast<const char*>(&n), sizeof n);
  b += a.bytes;
  return b;
}

// Writes DataArray elements for a group and, for appended data, collects the blocks.
class ArrayEmitter {
 public:
  explicit ArrayEmitter(VtuEncoding enc) : enc_(enc) {}
  void emit(std::ostringstream& x, const Array& a, const char* indent) {
    x << indent << "<DataArray type=\"" << a.type << "\"";
    if (!a.name.empty()) x << " Name=\"" << a.name << "\"";
    if (a.components != 1) x << " NumberOfComponents=\"" << a.components << "\"";
    if (enc_ == VtuEncoding::AppendedRaw) {
      x << " format=\"appended\" offset=\"" << appended_.size() << "\"/>\n";
      appended_ += block(a);
    } else {
      x << " format=\"binary\">\n" << indent << "  " << base64(block(a)) << "\n"
        << indent << "</DataArray>\n";
    }
  }
  // closes the file: the appended section (raw bytes after '_') and the root element
  void finish(std::ostringstream& x) {
    if (enc_ == VtuEncoding::AppendedRaw) {
      x << "  <AppendedData encoding=\"raw\">\n_";
      x.write(appended_.data(), std::streamsize(appended_.size()));
      x << "\n  </AppendedData>\n";
    }
    x << "</VTKFile>\n";
  }

 private:
  VtuEncoding enc_;
  std::string appended_;
};

void header(std::ostringstream& x, const char* type) {
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"" << type
    << "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
}

// the unstructured-grid body shared by particles and meshes
std::string unstructuredGrid(std::size_t points, std::size_t cells, const Array& pointsArray,
                             const std::vector<Array>& pointData,
                             const std::vector<Array>& cellData, const Array& connectivity,
                             const Array& offsets, const Array& types, VtuEncoding enc) {
  std::ostringstream x;
  ArrayEmitter em(enc);
  header(x, "UnstructuredGrid");
  x << "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" << points << "\" NumberOfCells=\""
    << cells << "\">\n";
  x << "      <PointData>\n";
  for (const Array& a : pointData) em.emit(x, a, "        ");
  x << "      </PointData>\n      <CellData>\n";
  for (const Array& a : cellData) em.emit(x, a, "        ");
  x << "      </CellData>\n      <Points>\n";
  em.emit(x, pointsArray, "        ");
  x << "      </Points>\n      <Cells>\n";
  em.emit(x, connectivity, "        ");
  em.emit(x, offsets, "        ");
  em.emit(x, types, "        ");
  x << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  em.finish(x);
  return x.str();
}

constexpr uint8_t kVtkVertex = 1;
constexpr uint8_t kVtkTriangle = 5;

}  // namespace

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8 |
                       uint32_t(uint8_t(in[i + 2]));
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  // the last one or two bytes, padded with '='
  if (i < in.size()) {
    uint32_t v = uint32_t(uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) v |= uint32_t(uint8_t(in[i + 1])) << 8;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string particleVtu(const ParticleState& p, VtuEncoding enc) {
  const std::size_t n = p.size();
  // id order: slot of each particle sorted by id (ids are unique)
  std::vector<std::size_t> order(n);
  {
    int64_t maxId = -1;
    for (int64_t id : p.id) maxId = std::max(maxId, id);
    std::vector<int64_t> slotOf(std::size_t(maxId + 1), -1);
    for (std::size_t i = 0; i < n; ++i) slotOf[p.id[i]] = int64_t(i);
    std::size_t k = 0;
    for (int64_t s : slotOf)
      if (s >= 0) order[k++] = std::size_t(s);
  }
  auto vec3 = [&](const std::vector<double>& a, const std::vector<double>& b,
                  const std::vector<double>& c) {
    std::vector<double> v(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      v[3 * k] = a[order[k]];
      v[3 * k + 1] = b[order[k]];
      v[3 * k + 2] = c[order[k]];
    }
    return v;
  };
  auto gather = [&](const auto& a) {
    std::vector<std::decay_t<decltype(a[0])>> v(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = a[order[k]];
    return v;
  };
  std::vector<Array> pd;
  pd.push_back(makeArray("Float64", "radius", 1, gather(p.radius)));
  pd.push_back(makeArray("Float64", "velocity", 3, vec3(p.vx, p.vy, p.vz)));
  pd.push_back(makeArray("Float64", "angular_velocity", 3, vec3(p.wx, p.wy, p.wz)));
  pd.push_back(makeArray("Float64", "force", 3, vec3(p.fx, p.fy, p.fz)));
  pd.push_back(makeArray("Int64", "id", 1, gather(p.id)));
  pd.push_back(makeArray("Int32", "material", 1, gather(p.material)));
  // one vertex cell per particle
  std::vector<int64_t> conn(n), offs(n);
  for (std::size_t k = 0; k < n; ++k) {
    conn[k] = int64_t(k);
    offs[k] = int64_t(k + 1);
  }
  std::vector<uint8_t> types(n, kVtkVertex);
  return unstructuredGrid(n, n, makeArray("Float64", "", 3, vec3(p.x, p.y, p.z)), pd, {},
                          makeArray("Int64", "connectivity", 1, conn),
                          makeArray("Int64", "offsets", 1, offs),
                          makeArray("UInt8", "types", 1, types), enc);
}

Status writeParticleVtu(const std::string& path, const ParticleState& p, VtuEncoding enc) {
  return io::writeFileAtomic(path, particleVtu(p, enc));
}

Result<std::string> triangleMeshVtu(const std::vector<Vec3>& vertices,
                                    const std::vector<std::array<int32_t, 3>>& triangles,
                                    const std::vector<CellField>& cellData, VtuEncoding enc) {
  const std::size_t nv = vertices.size(), nt = triangles.size();
  std::vector<double> pts(3 * nv);
  for (std::size_t k = 0; k < nv; ++k)
    for (int c = 0; c < 3; ++c) pts[3 * k + c] = vertices[k][c];
  std::vector<int64_t> conn(3 * nt), offs(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int c = 0; c < 3; ++c) {
      const int32_t v = triangles[t][c];
      if (v < 0 || std::size_t(v) >= nv)
        return Error{"mesh output: triangle " + std::to_string(t) + " names vertex " +
                     std::to_string(v) + " of " + std::to_string(nv)};
      conn[3 * t + c] = v;
    }
    offs[t] = int64_t(3 * (t + 1));
  }
  std::vector<Array> cd;
  for (const CellField& f : cellData) {
    if ((f.components != 1 && f.components != 3) || f.values.size() != nt * f.components)
      return Error{"mesh output: cell field '" + f.name + "' has " +
                   std::to_string(f.values.size()) + " values for " + std::to_string(nt) +
                   " triangles of " + std::to_string(f.components) + " components (1 or 3)"};
    cd.push_back(makeArray("Float64", f.name, f.components, f.values));
  }
  std::vector<uint8_t> types(nt, kVtkTriangle);
  return unstructuredGrid(nv, nt, makeArray("Float64", "", 3, pts), {}, cd,
                          makeArray("Int64", "connectivity", 1, conn),
                          makeArray("Int64", "offsets", 1, offs),
                          makeArray("UInt8", "types", 1, types), enc);
}

Status writeTriangleMeshVtu(const std::string& path, const std::vector<Vec3>& vertices,
                            const std::vector<std::array<int32_t, 3>>& triangles,
                            const std::vector<CellField>& cellData, VtuEncoding enc) {
  auto xml = triangleMeshVtu(vertices, triangles, cellData, enc);
  if (!xml) return xml.error();
  return io::writeFileAtomic(path, *xml);
}

std::string pvdCollection(const std::vector<PvdEntry>& entries) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n  <Collection>\n";
  char t[32];
  for (const PvdEntry& e : entries) {
    // %.17g: times round-trip, so ParaView orders snapshots exactly as simulated
    std::snprintf(t, sizeof t, "%.17g", e.time);
    x << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << e.file
      << "\"/>\n";
  }
  x << "  </Collection>\n</VTKFile>\n";
  return x.str();
}

Status writePvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  return io::writeFileAtomic(path, pvdCollection(entries));
}

}  // namespace dem::output
