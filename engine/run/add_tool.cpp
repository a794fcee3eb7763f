// dem::addTool and dem::addModelTools (dem/tool.hpp): the tool room's (tool/tool_add.hpp), with
// a tool's mesh file read by io/mesh/ and its force CSV written by output/tool_report.hpp.
#include "dem/tool.hpp"
#include "io/mesh/mesh_loader.hpp"
#include "output/tool_report.hpp"
#include "tool/tool_add.hpp"

namespace dem {

namespace {

constexpr ToolFiles kToolFiles{&loadToolMesh, &openToolCsv};

}  // namespace

Result<ToolId> addTool(World& world, const ToolSpec& spec) {
  return addTool(world, spec, kToolFiles);
}

Result<ToolId> addTool(World& world, const ToolSpec& spec, std::shared_ptr<const ToolMesh> mesh) {
  return addTool(world, spec, std::move(mesh), kToolFiles);
}

Status addModelTools(World& world) { return addModelTools(world, kToolFiles); }

}  // namespace dem
