// A uniform grid of cubic cells over a box, numbered x fastest, then y, then z: the neighbour
// list's grid (its rows follow this numbering) and the order bodies are re-sorted into.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

// The smallest box holding the points (lower and upper corners); a point at the origin for none.
inline std::pair<Vec3, Vec3> bounding_box(const std::vector<Vec3>& points) {
  if (points.empty()) return {Vec3::Zero(), Vec3::Zero()};
  Vec3 lo = points.front(), hi = points.front();
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

struct CellGrid {
  // Cells `width` wide from `lo`, as many along each axis as reach `hi`.
  CellGrid(const Vec3& lo_, const Vec3& hi, double width)
      : lo(lo_),
        inv_width(1.0 / width),
        nx(static_cast<int>((hi.x() - lo.x()) * inv_width) + 1),
        ny(static_cast<int>((hi.y() - lo.y()) * inv_width) + 1),
        nz(static_cast<int>((hi.z() - lo.z()) * inv_width) + 1) {}

  // The cell of a point in the box (a point on its upper faces is in the last cells).
  Eigen::Vector3i coords(const Vec3& p) const {
    return Eigen::Vector3i(std::min(nx - 1, static_cast<int>((p.x() - lo.x()) * inv_width)),
                           std::min(ny - 1, static_cast<int>((p.y() - lo.y()) * inv_width)),
                           std::min(nz - 1, static_cast<int>((p.z() - lo.z()) * inv_width)));
  }
  // The number of the first cell of the run along x at (y, z), and of a cell.
  long line(int y, int z) const { return (static_cast<long>(z) * ny + y) * nx; }
  long index(const Eigen::Vector3i& c) const { return line(c.y(), c.z()) + c.x(); }
  long cells() const { return static_cast<long>(nx) * ny * nz; }

  Vec3 lo;
  double inv_width;
  int nx, ny, nz;
};

}  // namespace vf::dem
