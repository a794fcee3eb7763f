// Mesh files: PLY and OFF through our readers (mesh_readers.hpp: assimp's take the process
// down on corrupt files), every other format through assimp 5.2 (the only file that includes
// assimp). assimp does no unit conversion and keeps an STL's per-facet normals apart, so
// DropNormals comes before JoinIdenticalVertices (else a box keeps 24 vertices and has no
// edge adjacency); PreTransformVertices flattens multi-object files into the root frame.
#include "io/mesh/mesh_loader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/mesh/mesh_readers.hpp"

namespace dem {

Result<ToolMesh> loadToolMesh(const std::string& path, double scale) {
  if (!(scale > 0.0)) return Error{path + ": mesh scale must be > 0 (mesh units to metres)"};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return Error{path + ": cannot open the mesh file (missing or not a file)"};
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Error{path + ": cannot open the mesh file (unreadable)"};
    std::string head(512, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    const bool ply = isPlyFile(path, head), off = !ply && isOffFile(path, head);
    if (ply || off) {
      in.clear();
      in.seekg(0);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      Result<RawMesh> raw = ply ? readPly(path, bytes) : readOff(path, bytes);
      if (!raw) return raw.error();
      for (Vec3& p : raw->vertices) p *= scale;
      return buildToolMesh(raw->vertices, raw->triangles, path, raw->nonTriangles);
    }
  }
  Assimp::Importer imp;
  // points and lines are removed by the importer; we count what is left over
  const unsigned flags = aiProcess_Triangulate | aiProcess_DropNormals |
                         aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices;
  auto cannotRead = [&](std::string why) {
    if (why.empty()) why = "unknown reason";
    return Error{path + ": cannot read the mesh (" + why +
                 "); expected a mesh format assimp reads (STL, OBJ, PLY, ...)"};
  };
  // read and validate first, then check every face index ourselves, and only then run the
  // post-processing: assimp 5.2's steps abort the process on a face that names a vertex the
  // mesh does not have, or on a face with no vertices (found by fuzz/fuzz_mesh_loader)
  const aiScene* s = imp.ReadFile(path, aiProcess_ValidateDataStructure);
  if (!s) return cannotRead(imp.GetErrorString());
  for (unsigned mi = 0; mi < s->mNumMeshes; ++mi) {
    const aiMesh* m = s->mMeshes[mi];
    if (!m) return cannotRead("a mesh entry is empty");
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      // an empty face counts as a polygon, and triangulating it trips an assert that aborts
      if (m->mFaces[f].mNumIndices == 0 || !m->mFaces[f].mIndices)
        return cannotRead("face " + std::to_string(f) + " has no vertices");
      for (unsigned k = 0; k < m->mFaces[f].mNumIndices; ++k)
        if (m->mFaces[f].mIndices[k] >= m->mNumVertices)
          return cannotRead("face " + std::to_string(f) + " refers to vertex " +
                            std::to_string(m->mFaces[f].mIndices[k]) + " of " +
                            std::to_string(m->mNumVertices));
    }
  }
  s = imp.ApplyPostProcessing(flags);
  if (!s) return cannotRead(imp.GetErrorString());
  std::vector<Vec3> v;
  std::vector<std::array<int32_t, 3>> t;
  std::size_t nonTri = 0;
  for (unsigned mi = 0; mi < s->mNumMeshes; ++mi) {
    const aiMesh* m = s->mMeshes[mi];
    const int32_t base = int32_t(v.size());
    for (unsigned k = 0; k < m->mNumVertices; ++k)
      v.emplace_back(scale * double(m->mVertices[k].x), scale * double(m->mVertices[k].y),
                     scale * double(m->mVertices[k].z));
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) {
        ++nonTri;
        continue;
      }
      t.push_back({base + int32_t(face.mIndices[0]), base + int32_t(face.mIndices[1]),
                   base + int32_t(face.mIndices[2])});
    }
  }
  return buildToolMesh(v, t, path, nonTri);
}

}  // namespace dem
