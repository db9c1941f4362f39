// Clumps of spheres for the media shapes and their approximation quality (clump_builder.hpp).
#include "virtual_finishing/dem/clump_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/random.hpp"

namespace vf::dem {

namespace {

constexpr double kSqrt3 = 1.7320508075688772;
constexpr double kVoxelsPerThickness = 24.0;    // grid of the greedy placement, per 2 x largest inscribed radius
constexpr double kMaxGridPoints = 2e6;          // larger grids (very long or very steeply cut bodies) are refused
constexpr double kMinGainFraction = 1e-3;       // a sphere must add 0.1 % of the volume
constexpr double kSamplesPerThickness = 150.0;  // surface sampling of the quality check
constexpr int kVolumeSamples = 1 << 21;         // Monte Carlo points of the volume check
constexpr std::uint64_t kSeed = 20220517u;
constexpr double kVolumeWeight = 0.5;          // share of the volume term in the placement score
// The surface term of the score: sum over surface samples of (distance to the clump)^4, so the
// largest gaps (the tips and edges) weigh most.
inline double pow4(double d) {
  const double d2 = d * d;
  return d2 * d2;
}

std::string mm(double metres) {
  std::ostringstream s;
  s << std::setprecision(3) << metres * 1e3;
  return s.str();
}

// ---------------------------------------------------------------- greedy placement

struct Grid {
  double h = 0.0;
  int i0[3] = {0, 0, 0};  // absolute index of the first grid point per axis (point = index * h)
  int n[3] = {0, 0, 0};
  std::vector<double> depth;        // exact inscribed radius at each grid point (< 0 outside)
  std::vector<unsigned char> covered;
  long inside = 0;

  int index(int a, int b, int c) const { return (c * n[1] + b) * n[0] + a; }
  Vec3 point(int a, int b, int c) const { return h * Vec3(i0[0] + a, i0[1] + b, i0[2] + c); }
};

Grid make_grid(const SolidShape& s, const MediaShapeParams& params) {
  Grid g;
  g.h = 2.0 * s.max_inscribed_radius() / kVoxelsPerThickness;
  Vec3 lo, hi;
  s.bounds(lo, hi);
  const Vec3 cells = (2.0 * lo.cwiseAbs().cwiseMax(hi.cwiseAbs()) / g.h).array() + 1.0;
  if (cells.prod() > kMaxGridPoints) {
    std::ostringstream why;
    why << params.where("length_mm") << ": the body is too long or too steeply cut for its thickness to build a clump "
        << "(its bounding box is " << mm(hi.z() - lo.z()) << " mm long and its largest inscribed sphere "
        << mm(2.0 * s.max_inscribed_radius()) << " mm across)";
    throw ConfigError(why.str());
  }
  for (int a = 0; a < 3; ++a) {
    // Symmetric about the origin, so the grid has the shape's mirror symmetry y -> -y.
    const int m = static_cast<int>(std::ceil(std::max(-lo[a], hi[a]) / g.h));
    g.i0[a] = -m;
    g.n[a] = 2 * m + 1;
  }
  const std::size_t total = static_cast<std::size_t>(g.n[0]) * g.n[1] * g.n[2];
  g.depth.resize(total);
  g.covered.assign(total, 0);
  for (int c = 0; c < g.n[2]; ++c)
    for (int b = 0; b < g.n[1]; ++b)
      for (int a = 0; a < g.n[0]; ++a) {
        const double d = s.depth(g.point(a, b, c));
        g.depth[g.index(a, b, c)] = d;
        if (d >= 0.0) ++g.inside;
      }
  return g;
}

// Uncovered inside voxels within `radius` of grid point (a, b, c); marks them when `mark`.
long coverage(Grid& g, int a, int b, int c, double radius, bool mark) {
  const double r2 = (radius / g.h) * (radius / g.h);
  const int m = static_cast<int>(std::floor(radius / g.h));
  long count = 0;
  for (int dc = -m; dc <= m; ++dc) {
    const int cc = c + dc;
    if (cc < 0 || cc >= g.n[2]) continue;
    for (int db = -m; db <= m; ++db) {
      const int bb = b + db;
      if (bb < 0 || bb >= g.n[1]) continue;
      const double rest = r2 - double(dc * dc + db * db);
      if (rest < 0.0) continue;
      const int ma = static_cast<int>(std::floor(std::sqrt(rest)));
      for (int da = -ma; da <= ma; ++da) {
        const int aa = a + da;
        if (aa < 0 || aa >= g.n[0]) continue;
        const int k = g.index(aa, bb, cc);
        if (g.depth[k] >= 0.0 && !g.covered[k]) {
          ++count;
          if (mark) g.covered[k] = 1;
        }
      }
    }
  }
  return count;
}

// ---------------------------------------------------------------- quality

void fibonacci_sphere(const Vec3& c, double r, int n, std::vector<Vec3>& out) {
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    out.push_back(c + r * Vec3(rho * std::cos(phi), rho * std::sin(phi), z));
  }
}

struct SurfacePoint {
  Vec3 p;
  Vec3 n;  // outward normal of the face it was sampled on
};

// Regular samples of the true surface, every face with its edges and corners.
std::vector<SurfacePoint> true_surface(const SolidShape& s, double spacing) {
  std::vector<SurfacePoint> out;
  if (s.kind == MediaKind::Sphere) {
    const double r = 0.5 * s.diameter;
    std::vector<Vec3> pts;
    fibonacci_sphere(Vec3::Zero(), r, static_cast<int>(std::ceil(4.0 * kPi * r * r / (spacing * spacing))), pts);
    for (const Vec3& p : pts) out.push_back({p, p.normalized()});
    return out;
  }
  const double t = std::tan(s.end_cut), L = s.length;
  const Vec3 n_top(-std::sin(s.end_cut), 0.0, std::cos(s.end_cut));
  const int nu = static_cast<int>(std::ceil(L / spacing));
  auto on_lateral = [&](double x, double y, const Vec3& n) {
    for (int k = 0; k <= nu; ++k) {
      const double u = -0.5 * L + L * k / nu;
      out.push_back({Vec3(x, y, u + t * x), n});
    }
  };
  auto on_ends = [&](double x, double y) {
    out.push_back({Vec3(x, y, 0.5 * L + t * x), n_top});
    out.push_back({Vec3(x, y, -0.5 * L + t * x), -n_top});
  };
  if (s.kind == MediaKind::AngleCutCylinder) {
    const double r = 0.5 * s.diameter;
    const int nt = static_cast<int>(std::ceil(2.0 * kPi * r / spacing));
    for (int i = 0; i < nt; ++i) {
      const double th = 2.0 * kPi * i / nt;
      on_lateral(r * std::cos(th), r * std::sin(th), Vec3(std::cos(th), std::sin(th), 0.0));
    }
    const int nr = static_cast<int>(std::ceil(r / spacing));
    for (int k = 0; k <= nr; ++k) {
      const double rho = r * k / nr;
      const int m = std::max(1, static_cast<int>(std::ceil(2.0 * kPi * rho / spacing)));
      for (int i = 0; i < m; ++i) {
        const double th = 2.0 * kPi * i / m;
        on_ends(rho * std::cos(th), rho * std::sin(th));
      }
    }
  } else {
    const double r_in = s.edge / (2.0 * kSqrt3);
    const std::array<Eigen::Vector2d, 3> v = {Eigen::Vector2d(-r_in, -0.5 * s.edge),
                                              Eigen::Vector2d(-r_in, 0.5 * s.edge),
                                              Eigen::Vector2d(2.0 * r_in, 0.0)};
    const int ne = static_cast<int>(std::ceil(s.edge / spacing));
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector2d& a = v[e];
      const Eigen::Vector2d& b = v[(e + 1) % 3];
      const Eigen::Vector2d d = b - a;
      const Vec3 n = Vec3(d.y(), -d.x(), 0.0).normalized() * (e == 0 ? -1.0 : 1.0);
      for (int i = 0; i <= ne; ++i) {
        const Eigen::Vector2d q = a + d * (double(i) / ne);
        on_lateral(q.x(), q.y(), n.dot(Vec3(q.x(), q.y(), 0.0)) >= 0.0 ? n : Vec3(-n));
      }
    }
    for (int i = 0; i <= ne; ++i)
      for (int j = 0; i + j <= ne; ++j) {
        const Eigen::Vector2d q = v[0] + (v[1] - v[0]) * (double(i) / ne) + (v[2] - v[0]) * (double(j) / ne);
        on_ends(q.x(), q.y());
      }
  }
  return out;
}

// Distance along the ray q + s n (s >= 0) to where it leaves the union of spheres.
double ray_exit(const Vec3& q, const Vec3& n, const std::vector<SphereSpec>& sp) {
  double s_cur = 0.0;
  for (bool moved = true; moved;) {
    moved = false;
    for (const SphereSpec& b : sp) {
      const Vec3 d = q + s_cur * n - b.offset;
      const double bq = d.dot(n), cq = d.squaredNorm() - b.radius * b.radius;
      if (cq >= 0.0) continue;  // the current point is not inside this sphere
      const double exit = s_cur - bq + std::sqrt(bq * bq - cq);
      if (exit > s_cur + 1e-15) s_cur = exit, moved = true;
    }
  }
  return s_cur;
}

}  // namespace

std::vector<SphereSpec> build_clump(const MediaShapeParams& params) {
  const SolidShape& s = params.solid;
  const ClumpParams& cp = params.clump;
  if (s.kind == MediaKind::Sphere) return {SphereSpec{Vec3::Zero(), 0.5 * s.diameter}};

  Grid g = make_grid(s, params);
  const double r_min = cp.min_radius_fraction * s.max_inscribed_radius();
  auto usable = [&](int a, int b, int c) {
    return a >= 0 && b >= 0 && c >= 0 && a < g.n[0] && b < g.n[1] && c < g.n[2] &&
           g.depth[g.index(a, b, c)] >= r_min;
  };
  const double wv = kVolumeWeight;
  // Surface samples on the grid spacing; cur = distance to the clump so far (to the centroid at first).
  const std::vector<SurfacePoint> surf = true_surface(s, 2.0 * g.h);
  std::vector<double> cur(surf.size()), cur_p(surf.size());
  double surf_left = 0.0;
  long vol_left = g.inside;
  for (std::size_t i = 0; i < surf.size(); ++i) {
    cur[i] = surf[i].p.norm();
    cur_p[i] = pow4(cur[i]);
    surf_left += cur_p[i];
  }
  struct Gain { double volume = 0.0, surface = 0.0; };
  auto gain = [&](int a, int b, int c, double radius) {
    Gain r;
    r.volume = double(coverage(g, a, b, c, radius, false));
    const Vec3 o = g.point(a, b, c);
    for (std::size_t i = 0; i < surf.size(); ++i) {
      const double d = std::max(0.0, (surf[i].p - o).norm() - radius);
      if (d < cur[i]) r.surface += cur_p[i] - pow4(d);
    }
    return r;
  };
  auto score = [&](const Gain& x) {
    return wv * x.volume / std::max<double>(1.0, vol_left) + (1.0 - wv) * x.surface / std::max(1e-300, surf_left);
  };
  const long min_voxels = std::max<long>(1, std::lround(std::ceil(kMinGainFraction * g.inside)));

  struct Cand {
    int a, b, c;
    double radius, centre_distance2;
    Gain bound;  // raw gains when last evaluated: upper bounds, both only shrink as spheres are added
    int stamp;   // step of that evaluation, -1: never
    bool dead;   // adds less than min_voxels: never again eligible
  };
  std::vector<Cand> cand;
  for (int c = 0; c < g.n[2]; ++c)
    for (int b = 0; b < g.n[1]; ++b)
      for (int a = 0; a < g.n[0]; ++a) {
        if ((g.i0[0] + a) % 2 || (g.i0[1] + b) % 2 || (g.i0[2] + c) % 2 || !usable(a, b, c)) continue;
        const double rad = g.depth[g.index(a, b, c)] + cp.max_protrusion;
        cand.push_back({a, b, c, rad, g.point(a, b, c).squaredNorm(), Gain{}, -1, false});
      }

  std::vector<SphereSpec> out;
  for (int step = 0; step < cp.sphere_count; ++step) {
    // Lazy greedy: pick the best by its bound; if the bound is fresh it is the true best.
    int best = -1;
    double best_score = 0.0;
    while (true) {
      best = -1;
      for (int i = 0; i < static_cast<int>(cand.size()); ++i) {
        Cand& x = cand[i];
        if (x.dead) continue;
        if (x.stamp < 0) x.bound = gain(x.a, x.b, x.c, x.radius), x.stamp = step;
        const double sc = score(x.bound);
        if (best < 0 || sc > best_score ||
            (sc == best_score && x.centre_distance2 < cand[best].centre_distance2)) best = i, best_score = sc;
      }
      if (best < 0) break;
      Cand& x = cand[best];
      if (x.stamp == step) {
        if (x.bound.volume >= min_voxels) break;
        x.dead = true;
        continue;
      }
      x.bound = gain(x.a, x.b, x.c, x.radius);
      x.stamp = step;
    }
    if (best < 0) {
      std::ostringstream why;
      why << params.where("clump.sphere_count") << " = " << cp.sphere_count << ": only " << step
          << " spheres can be placed in this " << media_kind_name(s.kind)
          << ": a further sphere of radius >= " << mm(r_min) << " mm (clump.min_radius_fraction = "
          << cp.min_radius_fraction << " of the inscribed radius " << mm(s.max_inscribed_radius())
          << " mm) would add less than " << 100.0 * kMinGainFraction << " % of the volume";
      throw ConfigError(why.str());
    }
    // Hill climb on the full grid from the chosen candidate.
    int a = cand[best].a, b = cand[best].b, c = cand[best].c;
    double rad = cand[best].radius;
    for (bool moved = true; moved;) {
      moved = false;
      int ba = a, bb = b, bc = c;
      double brad = rad, bscore = best_score;
      for (int dc = -1; dc <= 1; ++dc)
        for (int db = -1; db <= 1; ++db)
          for (int da = -1; da <= 1; ++da) {
            if ((!da && !db && !dc) || !usable(a + da, b + db, c + dc)) continue;
            const double r = g.depth[g.index(a + da, b + db, c + dc)] + cp.max_protrusion;
            const Gain gn = gain(a + da, b + db, c + dc, r);
            if (gn.volume < min_voxels) continue;
            const double sc = score(gn);
            if (sc > bscore) ba = a + da, bb = b + db, bc = c + dc, brad = r, bscore = sc;
          }
      if (bscore > best_score) a = ba, b = bb, c = bc, rad = brad, best_score = bscore, moved = true;
    }
    vol_left -= coverage(g, a, b, c, rad, true);
    const Vec3 o = g.point(a, b, c);
    surf_left = 0.0;
    for (std::size_t i = 0; i < surf.size(); ++i) {
      const double d = std::max(0.0, (surf[i].p - o).norm() - rad);
      if (d < cur[i]) cur[i] = d, cur_p[i] = pow4(d);
      surf_left += cur_p[i];
    }
    out.push_back({o, rad});
  }
  return out;
}

ClumpQuality clump_quality(const MediaShape& shape) {
  const SolidShape& s = shape.params.solid;
  const std::vector<SphereSpec>& sp = shape.shape_spheres;
  ClumpQuality q;
  q.sphere_count = static_cast<int>(sp.size());
  q.true_volume = shape.mass.volume;

  // Volume of the union by Monte Carlo in the common bounding box.
  Vec3 lo, hi;
  s.bounds(lo, hi);
  for (const SphereSpec& b : sp) {
    lo = lo.cwiseMin(b.offset - Vec3::Constant(b.radius));
    hi = hi.cwiseMax(b.offset + Vec3::Constant(b.radius));
  }
  const Vec3 ext = hi - lo;
  Random rng(kSeed);
  long only_clump = 0, only_true = 0;
  for (int i = 0; i < kVolumeSamples; ++i) {
    const Vec3 p = lo + Vec3(rng.uniform() * ext.x(), rng.uniform() * ext.y(), rng.uniform() * ext.z());
    const bool in_true = s.contains(p);
    bool in_clump = false;
    for (const SphereSpec& b : sp)
      if ((p - b.offset).squaredNorm() <= b.radius * b.radius) { in_clump = true; break; }
    if (in_clump && !in_true) ++only_clump;
    if (in_true && !in_clump) ++only_true;
  }
  const double box = ext.x() * ext.y() * ext.z(), n = kVolumeSamples;
  const double mean = (only_clump - only_true) / n;
  const double var = (only_clump + only_true) / n - mean * mean;
  q.clump_volume = q.true_volume + box * mean;
  q.volume_error = box * mean / q.true_volume;
  q.volume_error_sigma = box * std::sqrt(var / n) / q.true_volume;

  const double spacing = s.thickness() / kSamplesPerThickness;
  // True surface -> clump surface.
  for (const SurfacePoint& t : true_surface(s, spacing)) {
    double d_out = 1e300;
    bool inside = false;
    for (const SphereSpec& b : sp) {
      const double d = (t.p - b.offset).norm() - b.radius;
      d_out = std::min(d_out, d);
      if (d < 0.0) inside = true;
    }
    q.true_to_clump = std::max(q.true_to_clump, inside ? ray_exit(t.p, t.n, sp) : d_out);
  }
  // Clump outer surface -> true surface.
  auto outer = [&](const Vec3& p, int skip1, int skip2) {
    for (int k = 0; k < static_cast<int>(sp.size()); ++k) {
      if (k == skip1 || k == skip2) continue;
      if ((p - sp[k].offset).norm() < sp[k].radius - 1e-12) return false;
    }
    return true;
  };
  auto consider = [&](const Vec3& p) {
    const double d = s.depth(p);
    if (d >= 0.0) {
      q.clump_to_true = std::max(q.clump_to_true, d);
    } else {
      const double out = s.distance_outside(p);
      q.clump_to_true = std::max(q.clump_to_true, out);
      q.max_protrusion = std::max(q.max_protrusion, out);
    }
  };
  std::vector<Vec3> pts;
  for (int j = 0; j < static_cast<int>(sp.size()); ++j) {
    pts.clear();
    const double r = sp[j].radius;
    fibonacci_sphere(sp[j].offset, r, static_cast<int>(std::ceil(4.0 * kPi * r * r / (spacing * spacing))), pts);
    for (const Vec3& p : pts)
      if (outer(p, j, -1)) consider(p);
    for (int k = j + 1; k < static_cast<int>(sp.size()); ++k) {
      const Vec3 e = sp[k].offset - sp[j].offset;
      const double d = e.norm(), r2 = sp[k].radius;
      if (d <= std::abs(r - r2) || d >= r + r2) continue;  // nested or apart: no circle
      const double along = (d * d + r * r - r2 * r2) / (2.0 * d);
      const double rho = std::sqrt(std::max(0.0, r * r - along * along));
      const Vec3 u = e / d, v = u.unitOrthogonal(), w = u.cross(v);
      const Vec3 centre = sp[j].offset + along * u;
      const int m = 16 + static_cast<int>(std::ceil(2.0 * kPi * rho / spacing));
      for (int i = 0; i < m; ++i) {
        const double th = 2.0 * kPi * i / m;
        const Vec3 p = centre + rho * (std::cos(th) * v + std::sin(th) * w);
        if (outer(p, j, k)) consider(p);
      }
    }
  }
  q.surface_distance = std::max(q.true_to_clump, q.clump_to_true);
  return q;
}

std::string describe_quality(const std::string& name, const ClumpQuality& q) {
  std::ostringstream s;
  s << std::fixed << name << ": " << q.sphere_count << " sphere" << (q.sphere_count == 1 ? "" : "s")
    << ", volume error " << std::showpos << std::setprecision(2) << 100.0 * q.volume_error << std::noshowpos
    << " % (+-" << 100.0 * q.volume_error_sigma << "), surface distance " << std::setprecision(3)
    << 1e3 * q.surface_distance << " mm (true->clump " << 1e3 * q.true_to_clump << ", clump->true "
    << 1e3 * q.clump_to_true << ", protrusion " << 1e3 * q.max_protrusion << ")";
  return s.str();
}

}  // namespace vf::dem
