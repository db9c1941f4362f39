#include "virtual_finishing/dem/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::dem {

namespace {

// Zero-area triangles have no normal and would only produce ghost contacts.
bool degenerate(const Vec3& a, const Vec3& b, const Vec3& c, double scale2) {
  return (b - a).cross(c - a).squaredNorm() <= 1e-24 * scale2 * scale2;
}

}  // namespace

double farthest_vertex_distance(const TriangleMesh& mesh) {
  double d = 0.0;
  for (const Vec3& v : mesh.vertices) d = std::max(d, v.norm());
  return d;
}

TriangleMesh make_mesh(std::string name, std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles,
                       std::vector<int> region, std::vector<std::string> region_names) {
  TriangleMesh m;
  if (region.empty()) {
    region.assign(triangles.size(), 0);
    region_names = {name};
  }
  m.region = std::move(region);
  m.region_names = std::move(region_names);
  m.name = std::move(name);
  m.vertices = std::move(vertices);
  m.triangles = std::move(triangles);
  m.normals.reserve(m.triangles.size());
  for (int t = 0; t < m.size(); ++t) {
    const Vec3 n = (m.vertex(t, 1) - m.vertex(t, 0)).cross(m.vertex(t, 2) - m.vertex(t, 0));
    m.normals.push_back(n.normalized());
  }
  return m;
}

TriangleMesh load_stl(const std::string& path, const MeshTransform& transform, int* dropped) {
  if (!std::filesystem::exists(path)) throw ConfigError("mesh file " + path + ": does not exist");
  Assimp::Importer importer;
  // No post-processing but triangulation: vertices are joined below by their coordinates, across
  // solids too (assimp's joining keeps corners of differently oriented faces apart, and works
  // per solid only).
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (!scene || !scene->mRootNode || scene->mNumMeshes == 0)
    throw ConfigError("mesh file " + path + ": cannot be read as STL: " + importer.GetErrorString());

  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> region;
  std::vector<std::string> region_names;
  std::map<std::array<float, 3>, int> index_of;  // STL stores floats: equal floats are one vertex
  int n_dropped = 0;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* am = scene->mMeshes[mi];
    std::vector<int> joined(am->mNumVertices);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      const Vec3 x = transform.scale * Vec3(p.x, p.y, p.z) + transform.translation;
      if (!x.allFinite()) throw ConfigError("mesh file " + path + ": vertex " + std::to_string(v) + " is not a finite number");
      const auto [it, added] = index_of.emplace(std::array<float, 3>{p.x, p.y, p.z}, static_cast<int>(vertices.size()));
      if (added) vertices.push_back(x);
      joined[v] = it->second;
    }
    const std::string solid = am->mName.length > 0 ? am->mName.C_Str() : "surface";
    const int region_id = static_cast<int>(region_names.size());
    region_names.push_back(solid);
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      std::array<int, 3> t{joined[face.mIndices[0]], joined[face.mIndices[1]], joined[face.mIndices[2]]};
      if (transform.flip_normals) std::swap(t[1], t[2]);
      if (degenerate(vertices[t[0]], vertices[t[1]], vertices[t[2]], 1.0)) {
        ++n_dropped;
        continue;
      }
      triangles.push_back(t);
      region.push_back(region_id);
    }
  }
  if (dropped) *dropped = n_dropped;
  if (triangles.empty())
    throw ConfigError("mesh file " + path + ": contains no usable triangles (" + std::to_string(n_dropped) +
                      " degenerate)");
  return make_mesh(std::filesystem::path(path).stem().string(), std::move(vertices), std::move(triangles),
                   std::move(region), std::move(region_names));
}

}  // namespace vf::dem
