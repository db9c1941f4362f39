// Surface grid of a planar mesh region (surface_grid.hpp).
#include "virtual_finishing/predict/surface_grid.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/predict/polygon_clip.hpp"

namespace vf::predict {

using vf::dem::ConfigError;
using vf::dem::Vec3;

namespace {

constexpr double kDeg = vf::dem::kPi / 180.0;
constexpr double kMaxCells = 1e7;  // a larger grid is a unit mistake (cell_size in mm?)

std::string name_of(const vf::dem::TriangleMesh& mesh, const std::string& region) {
  return "mesh '" + mesh.name + "': region '" + region + "'";
}

// Number of cells of size h covering `extent` (a hair of rounding does not add a sliver cell).
double cells_along(double extent, double h) { return std::max(1.0, std::ceil(extent / h - 1e-9)); }

}  // namespace

SurfaceGrid SurfaceGrid::from_region(const vf::dem::TriangleMesh& mesh, const std::string& region, double cell_size,
                                     double max_normal_deviation_deg) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size))
    throw ConfigError(name_of(mesh, region) + ": cell size must be > 0 m");
  const auto it = std::find(mesh.region_names.begin(), mesh.region_names.end(), region);
  if (it == mesh.region_names.end()) {
    std::string known;
    for (const std::string& r : mesh.region_names) known += (known.empty() ? "" : ", ") + r;
    throw ConfigError(name_of(mesh, region) + ": no such region (regions: " + known + ")");
  }
  const int id = static_cast<int>(it - mesh.region_names.begin());
  std::vector<int> tris;
  for (int t = 0; t < mesh.size(); ++t)
    if (t < static_cast<int>(mesh.region.size()) && mesh.region[t] == id) tris.push_back(t);
  if (tris.empty()) throw ConfigError(name_of(mesh, region) + ": has no triangles");

  // Plane: area-weighted mean normal, every triangle within the angle tolerance.
  Vec3 sum = Vec3::Zero();
  for (int t : tris) sum += 0.5 * (mesh.vertex(t, 1) - mesh.vertex(t, 0)).cross(mesh.vertex(t, 2) - mesh.vertex(t, 0));
  const double total = sum.norm();
  if (!(total > 0.0)) throw ConfigError(name_of(mesh, region) + ": is not planar, so it cannot be mapped (its normals cancel out)");
  const Vec3 n = sum / total;
  for (int t : tris) {
    const Vec3 nt = (mesh.vertex(t, 1) - mesh.vertex(t, 0)).cross(mesh.vertex(t, 2) - mesh.vertex(t, 0)).normalized();
    const double deviation = std::acos(std::clamp(nt.dot(n), -1.0, 1.0)) / kDeg;
    if (deviation > max_normal_deviation_deg) {
      std::ostringstream s;
      s << name_of(mesh, region) << ": is not planar, so it cannot be mapped: triangle " << t << " is "
        << std::setprecision(3) << deviation << " deg off the mean normal (tolerance " << max_normal_deviation_deg
        << " deg)";
      throw ConfigError(s.str());
    }
  }

  SurfaceGrid g;
  g.region_ = region;
  g.cell_size_ = cell_size;
  g.n_ = n;
  Vec3 u = Vec3::UnitX() - Vec3::UnitX().dot(n) * n;
  if (u.norm() < 1e-3) u = Vec3::UnitY() - Vec3::UnitY().dot(n) * n;
  g.u_ = u.normalized();
  g.v_ = n.cross(g.u_);

  // Bounding rectangle in (u, v) and the spread along n (parallel faces are not one plane).
  double umin = std::numeric_limits<double>::infinity(), vmin = umin, dmin = umin;
  double umax = -umin, vmax = -umin, dmax = -umin;
  for (int t : tris)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = mesh.vertex(t, k);
      umin = std::min(umin, p.dot(g.u_)), umax = std::max(umax, p.dot(g.u_));
      vmin = std::min(vmin, p.dot(g.v_)), vmax = std::max(vmax, p.dot(g.v_));
      dmin = std::min(dmin, p.dot(n)), dmax = std::max(dmax, p.dot(n));
    }
  const double extent = std::hypot(umax - umin, vmax - vmin);
  if (dmax - dmin > std::max(1e-9, extent * std::sin(max_normal_deviation_deg * kDeg))) {
    std::ostringstream s;
    s << name_of(mesh, region) << ": is not planar, so it cannot be mapped: its triangles lie up to "
      << std::setprecision(3) << (dmax - dmin) * 1e3 << " mm apart along the normal";
    throw ConfigError(s.str());
  }
  const double d = 0.5 * (dmin + dmax);
  g.width_ = umax - umin;
  g.height_ = vmax - vmin;
  g.origin_ = d * n + umin * g.u_ + vmin * g.v_;
  const double columns = cells_along(g.width_, cell_size), rows = cells_along(g.height_, cell_size);
  if (columns * rows > kMaxCells) {
    std::ostringstream s;
    s << name_of(mesh, region) << ": cell size " << cell_size << " m gives " << columns << " x " << rows
      << " cells, more than " << kMaxCells;
    throw ConfigError(s.str());
  }
  g.columns_ = static_cast<int>(columns);
  g.rows_ = static_cast<int>(rows);

  // Cell areas: each triangle clipped against the cells its bounding box touches, in cell units,
  // scaled from its projected area to its true area.
  g.area_.assign(static_cast<std::size_t>(g.columns_) * g.rows_, 0.0);
  for (int t : tris) {
    std::array<Vec2, 3> q;
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = mesh.vertex(t, k) - g.origin_;
      q[k] = Vec2(p.dot(g.u_), p.dot(g.v_)) / cell_size;
    }
    const double projected = 0.5 * std::abs((q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x());
    const double true_area =
        0.5 * (mesh.vertex(t, 1) - mesh.vertex(t, 0)).cross(mesh.vertex(t, 2) - mesh.vertex(t, 0)).norm();
    if (!(projected > 0.0)) continue;
    const double scale = true_area / projected;  // m^2 per (projected) cell unit
    const auto lo = [](double a, double b, double c, int count) {
      return std::clamp(static_cast<int>(std::floor(std::min({a, b, c}))), 0, count - 1);
    };
    const auto hi = [](double a, double b, double c, int count) {
      return std::clamp(static_cast<int>(std::floor(std::max({a, b, c}))), 0, count - 1);
    };
    const int c0 = lo(q[0].x(), q[1].x(), q[2].x(), g.columns_), c1 = hi(q[0].x(), q[1].x(), q[2].x(), g.columns_);
    const int r0 = lo(q[0].y(), q[1].y(), q[2].y(), g.rows_), r1 = hi(q[0].y(), q[1].y(), q[2].y(), g.rows_);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        // The outer cells reach to infinity so rounding at the region's edge loses no area.
        const double inf = std::numeric_limits<double>::infinity();
        const double x0 = c == 0 ? -inf : c, x1 = c == g.columns_ - 1 ? inf : c + 1;
        const double y0 = r == 0 ? -inf : r, y1 = r == g.rows_ - 1 ? inf : r + 1;
        g.area_[g.index(c, r)] += scale * triangle_area_in_rectangle(q, x0, y0, x1, y1);
      }
  }
  return g;
}

double SurfaceGrid::total_area() const { return std::accumulate(area_.begin(), area_.end(), 0.0); }

int SurfaceGrid::cell_of(const Vec3& p, double plane_tolerance) const {
  if (cells() == 0 || !p.allFinite()) return -1;
  const Vec3 rel = p - origin_;
  const double dn = rel.dot(n_);
  if (!(std::abs(dn) <= plane_tolerance)) return -1;
  const double s = rel.dot(u_) / cell_size_, t = rel.dot(v_) / cell_size_;  // cell units
  const int c = static_cast<int>(std::floor(s)), r = static_cast<int>(std::floor(t));
  if (c >= 0 && c < columns_ && r >= 0 && r < rows_ && area_[index(c, r)] > 0.0) return index(c, r);

  // Beyond the edge or in a cell without area: the nearest cell with area within the tolerance.
  const double reach = std::sqrt(std::max(0.0, plane_tolerance * plane_tolerance - dn * dn)) / cell_size_;
  const int k = static_cast<int>(std::ceil(reach)) + 1;
  const int cmin = std::max(0, c - k), cmax = std::min(columns_ - 1, c + k);
  const int rmin = std::max(0, r - k), rmax = std::min(rows_ - 1, r + k);
  int best = -1;
  double best_d2 = reach * reach;
  for (int rr = rmin; rr <= rmax; ++rr)
    for (int cc = cmin; cc <= cmax; ++cc) {
      if (!(area_[index(cc, rr)] > 0.0)) continue;
      const double ds = std::max({0.0, cc - s, s - (cc + 1)}), dt = std::max({0.0, rr - t, t - (rr + 1)});
      const double d2 = ds * ds + dt * dt;
      if (d2 <= best_d2) {
        if (best < 0 || d2 < best_d2) best = index(cc, rr);
        best_d2 = d2;
      }
    }
  return best;
}

}  // namespace vf::predict
