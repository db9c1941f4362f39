#include "virtual_finishing/dem/mesh_grid.hpp"

#include <algorithm>
#include <cmath>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::dem {

MeshGrid::MeshGrid(const TriangleMesh& mesh, double cell_size, double reach) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  lo.array() -= reach;
  hi.array() += reach;
  // Keep the grid to a sensible number of cells even for a large, finely meshed wall.
  const Vec3 extent = hi - lo;
  double h = cell_size;
  while ((extent / h).prod() > 4.0e6) h *= 1.25;
  origin_ = lo;
  inv_cell_ = 1.0 / h;
  nx_ = std::max(1, static_cast<int>(std::ceil(extent.x() * inv_cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(extent.y() * inv_cell_)));
  nz_ = std::max(1, static_cast<int>(std::ceil(extent.z() * inv_cell_)));

  // Each triangle goes into the cells its bounding box, grown by `reach`, overlaps.
  const long n_cells = static_cast<long>(nx_) * ny_ * nz_;
  std::vector<std::vector<int>> bins(n_cells);
  auto clamp_cell = [](double x, int n) { return std::min(n - 1, std::max(0, static_cast<int>(std::floor(x)))); };
  for (int t = 0; t < mesh.size(); ++t) {
    Vec3 tlo = mesh.vertex(t, 0).cwiseMin(mesh.vertex(t, 1)).cwiseMin(mesh.vertex(t, 2));
    Vec3 thi = mesh.vertex(t, 0).cwiseMax(mesh.vertex(t, 1)).cwiseMax(mesh.vertex(t, 2));
    tlo.array() -= reach;
    thi.array() += reach;
    const Vec3 a = (tlo - origin_) * inv_cell_, b = (thi - origin_) * inv_cell_;
    for (int z = clamp_cell(a.z(), nz_); z <= clamp_cell(b.z(), nz_); ++z)
      for (int y = clamp_cell(a.y(), ny_); y <= clamp_cell(b.y(), ny_); ++y)
        for (int x = clamp_cell(a.x(), nx_); x <= clamp_cell(b.x(), nx_); ++x)
          bins[(static_cast<long>(z) * ny_ + y) * nx_ + x].push_back(t);
  }
  cell_start_.assign(n_cells + 1, 0);
  for (long c = 0; c < n_cells; ++c) cell_start_[c + 1] = cell_start_[c] + static_cast<int>(bins[c].size());
  cell_items_.reserve(cell_start_.back());
  for (const auto& bin : bins) cell_items_.insert(cell_items_.end(), bin.begin(), bin.end());
}

MeshGrid::Range MeshGrid::candidates(const Vec3& p) const {
  const Vec3 q = (p - origin_) * inv_cell_;
  const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y())),
            z = static_cast<int>(std::floor(q.z()));
  if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_ || cell_items_.empty())
    return {nullptr, nullptr};
  const long c = (static_cast<long>(z) * ny_ + y) * nx_ + x;
  return {cell_items_.data() + cell_start_[c], cell_items_.data() + cell_start_[c + 1]};
}

}  // namespace vf::dem
