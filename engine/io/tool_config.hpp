#pragma once
// The `tools:` list of a scene file (keys in docs/tools.md). The scene loader calls
// readTools with the list's YamlValue (errors throw ErrorException naming file:line: key);
// parseTools is the same for a bare yaml-cpp node, returning a Status.
#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

#include "dem/error.hpp"
#include "dem/model.hpp"
#include "io/yaml_reader.hpp"

namespace dem {

// Appends one ToolSpec per list item to m.tools. Mesh paths are relative to baseDir (the
// scene file's folder). Materials must already be in m.materials, and the pair rows
// (particle material, tool material) in m.materials' table.
void readTools(const io::YamlValue& list, const std::filesystem::path& baseDir, Model& m);

Status parseTools(const YAML::Node& list, const std::string& file,
                  const std::filesystem::path& baseDir, Model& m);

}  // namespace dem
