#pragma once
// The plain particle file: one particle per line, columns
//   x y z radius [vx vy vz] [material]
// in SI units (m, m/s), separated by commas (CSV) or by spaces/tabs. '#' starts a comment
// (whole line or trailing); blank lines are skipped. An optional header line names the columns
// in that order (e.g. "x,y,z,radius,vx,vy,vz,material"). Every data line has the same number of
// columns: 4, 5 (with material), 7 (with velocity) or 8 (both). The material column holds a
// material name from the model; without it, the bed's material applies. Errors name the
// file, the line and the column.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/material.hpp"
#include "dem/math.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/world.hpp"

namespace dem::io {

struct ParticleRecord {
  Vec3 position = Vec3::Zero();  // m
  double radius = 0.0;           // m, > 0
  Vec3 velocity = Vec3::Zero();  // m/s; zero when the file has no velocity columns
  int material = -1;             // index in the model's MaterialTable (a particle material)
  int line = 0;                  // 1-based line in the file, for later messages
};

// Parses the text of a particle file; `name` is used in messages. defaultMaterial (an index,
// or -1 for none) applies when the file has no material column.
Result<std::vector<ParticleRecord>> parseParticleText(const std::string& text,
                                                      const std::string& name,
                                                      const MaterialTable& materials,
                                                      int defaultMaterial);
Result<std::vector<ParticleRecord>> readParticleFile(const std::string& path,
                                                     const MaterialTable& materials,
                                                     int defaultMaterial);

// Reads the bed file spec.path of model m (the bed's `file` source), in file order. When the
// model has a container, each centre must lie inside it.
Result<std::vector<ParticleRecord>> readBedFile(const Model& m, const FileBedSpec& spec);

// Reads spec.path and adds its particles to w (the bed's `file` source), in file order.
// When the model has a container, each centre must lie inside it. Returns the count added;
// on error nothing is added.
Result<int64_t> addParticlesFromFile(World& w, const FileBedSpec& spec);

// The world's particles in id order, with a header and full precision (%.17g, so reading
// the file back gives the same doubles).
Result<std::string> formatParticleText(const World& w);
// Writes formatParticleText(w) to path atomically.
Status writeParticleFile(const std::string& path, const World& w);

}  // namespace dem::io
