// A tool's surface as a .vtu (dem::writeToolVtu, dem/tool.hpp): the mesh at the tool's pose,
// each triangle with the last step's normal and shear load and the force on it.
#include <cstdio>
#include <string>
#include <vector>

#include "dem/tool.hpp"
#include "io/binary_io.hpp"
#include "tool/tool_effect.hpp"

namespace dem {

Status writeToolVtu(const World& world, ToolId id, const std::string& path) {
  const ToolEffect* t = toolEffect(world, id);
  if (!t) return noTool(id);
  const ToolMesh& m = t->mesh();
  const std::vector<TriangleLoad> loads = t->triangleLoads();
  const Mat3 R = t->rot;
  const Vec3 X = t->pose().position;
  std::string s;
  s.reserve(200 + m.v.size() * 60 + m.tri.size() * 120);
  char b[160];
  s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n";
  std::snprintf(b, sizeof b, "<Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", m.v.size(),
                m.tri.size());
  s += b;
  s += "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& p0 : m.v) {
    const Vec3 p = X + R * p0;
    std::snprintf(b, sizeof b, "%.10g %.10g %.10g\n", p.x(), p.y(), p.z());
    s += b;
  }
  s += "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (const auto& tr : m.tri) {
    std::snprintf(b, sizeof b, "%d %d %d\n", tr[0], tr[1], tr[2]);
    s += b;
  }
  s += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < m.tri.size(); ++k) s += std::to_string(3 * (k + 1)) + "\n";
  s += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < m.tri.size(); ++k) s += "5\n";
  s += "</DataArray>\n</Cells>\n<CellData>\n";
  s += "<DataArray type=\"Float64\" Name=\"normal_load_N\" format=\"ascii\">\n";
  for (const TriangleLoad& l : loads) {
    std::snprintf(b, sizeof b, "%.10g\n", l.normal);
    s += b;
  }
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"shear_load_N\" format=\"ascii\">\n";
  for (const TriangleLoad& l : loads) {
    std::snprintf(b, sizeof b, "%.10g\n", l.shear);
    s += b;
  }
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"force_N\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (const TriangleLoad& l : loads) {
    std::snprintf(b, sizeof b, "%.10g %.10g %.10g\n", l.force.x(), l.force.y(), l.force.z());
    s += b;
  }
  s += "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return io::writeFileAtomic(path, s);
}

}  // namespace dem
