#pragma once
// Adding tools to a World (dem::addTool, dem::addModelTools), with the files a tool names read
// and written by the rooms whose job that is: run/add_tool.cpp passes the mesh reader of
// io/mesh/ and the CSV report of output/tool_report.hpp. So the tool room reads and writes no
// files, and the rooms that do depend on tool, not tool on them.
#include <memory>
#include <string>

#include "dem/error.hpp"
#include "dem/tool.hpp"
#include "tool/tool_mesh.hpp"
#include "tool/tool_report_sink.hpp"

namespace dem {

class World;

struct ToolFiles {
  // reads the mesh file a spec names, scales it to metres and builds it (buildToolMesh)
  Result<ToolMesh> (*readMesh)(const std::string& path, double scale) = nullptr;
  // opens the force CSV a spec's report names, its header written; the sink's error() says
  // when it could not
  std::unique_ptr<ToolReportSink> (*openReport)(const std::string& path) = nullptr;
};

// dem::addTool and dem::addModelTools (dem/tool.hpp), with the tool's files through `files`.
Result<ToolId> addTool(World& world, const ToolSpec& spec, const ToolFiles& files);
// ... with the mesh the model built for the spec (null: read through `files`)
Result<ToolId> addTool(World& world, const ToolSpec& spec, std::shared_ptr<const ToolMesh> mesh,
                       const ToolFiles& files);
Status addModelTools(World& world, const ToolFiles& files);

}  // namespace dem
