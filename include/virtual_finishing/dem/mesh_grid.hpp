// Uniform cell grid over a mesh in its own (reference) frame: each cell lists the triangles
// that come within `reach` of any point of the cell. Built once per mesh; a moving mesh is
// queried with the sphere transformed into the mesh frame, so the grid never needs rebuilding.
#pragma once

#include <vector>

#include "virtual_finishing/dem/mesh.hpp"

namespace vf::dem {

class MeshGrid {
 public:
  MeshGrid() = default;
  MeshGrid(const TriangleMesh& mesh, double cell_size, double reach);

  // Triangles that may lie within `reach` of point p (mesh frame); empty outside the grid.
  struct Range { const int* begin; const int* end; };
  Range candidates(const Vec3& p) const;

 private:
  Vec3 origin_ = Vec3::Zero();
  double inv_cell_ = 1.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<int> cell_start_;   // CSR over cells
  std::vector<int> cell_items_;
};

}  // namespace vf::dem
