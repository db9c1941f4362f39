// True solids of the media, their exact mass properties, and media bodies (media_shape.hpp).
#include "virtual_finishing/dem/media_shape.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "virtual_finishing/dem/clump_builder.hpp"
#include "virtual_finishing/dem/config_error.hpp"

namespace vf::dem {

namespace {

constexpr double kSqrt3 = 1.7320508075688772;

// The faces of a cylinder or prism as convex pieces: half-spaces n.p <= d, and for the cylinder
// the infinite round cylinder x^2 + y^2 <= r^2.
struct HalfSpace {
  Vec3 n;    // unit outward normal
  double d;  // n.p <= d inside
};

struct Faces {
  std::array<HalfSpace, 5> planes;
  int plane_count = 0;
  double radius = -1.0;  // > 0: round lateral surface of this radius
};

Faces faces_of(const SolidShape& s) {
  Faces f;
  const double ca = std::cos(s.end_cut), sa = std::sin(s.end_cut);
  // Cut planes: z - t x = +-L/2, i.e. (-sin a, 0, cos a).p = +-(L/2) cos a.
  f.planes[f.plane_count++] = {Vec3(-sa, 0.0, ca), 0.5 * s.length * ca};
  f.planes[f.plane_count++] = {Vec3(sa, 0.0, -ca), 0.5 * s.length * ca};
  if (s.kind == MediaKind::AngleCutCylinder) {
    f.radius = 0.5 * s.diameter;
  } else {
    const double r_in = s.edge / (2.0 * kSqrt3);
    f.planes[f.plane_count++] = {Vec3(-1.0, 0.0, 0.0), r_in};                  // base, parallel to y
    f.planes[f.plane_count++] = {Vec3(0.5, 0.5 * kSqrt3, 0.0), r_in};
    f.planes[f.plane_count++] = {Vec3(0.5, -0.5 * kSqrt3, 0.0), r_in};
  }
  return f;
}

std::string mm(double metres) {
  std::ostringstream s;
  s << metres * 1e3;
  return s.str();
}

}  // namespace

const char* media_kind_name(MediaKind kind) {
  switch (kind) {
    case MediaKind::Sphere: return "sphere";
    case MediaKind::AngleCutCylinder: return "cylinder";
    case MediaKind::AngleCutPrism: return "prism";
  }
  return "?";
}

double SolidShape::thickness() const {
  if (kind == MediaKind::AngleCutPrism) return edge / kSqrt3;
  return diameter;
}

double SolidShape::max_inscribed_radius() const {
  if (kind == MediaKind::Sphere) return 0.5 * diameter;
  return std::min(0.5 * thickness(), 0.5 * length * std::cos(end_cut));
}

void SolidShape::bounds(Vec3& lo, Vec3& hi) const {
  if (kind == MediaKind::Sphere) {
    lo = Vec3::Constant(-0.5 * diameter);
    hi = Vec3::Constant(0.5 * diameter);
    return;
  }
  double x0, x1, y1;
  if (kind == MediaKind::AngleCutCylinder) {
    x0 = -0.5 * diameter, x1 = 0.5 * diameter, y1 = 0.5 * diameter;
  } else {
    x0 = -edge / (2.0 * kSqrt3), x1 = edge / kSqrt3, y1 = 0.5 * edge;
  }
  const double t = std::tan(end_cut);
  // z = u + t x with |u| <= L/2: extremes at the extremes of x.
  lo = Vec3(x0, -y1, -0.5 * length + t * x0);
  hi = Vec3(x1, y1, 0.5 * length + t * x1);
}

double SolidShape::depth(const Vec3& p) const {
  if (kind == MediaKind::Sphere) return 0.5 * diameter - p.norm();
  const Faces f = faces_of(*this);
  double d = 1e300;
  for (int i = 0; i < f.plane_count; ++i) d = std::min(d, f.planes[i].d - f.planes[i].n.dot(p));
  if (f.radius > 0.0) d = std::min(d, f.radius - std::hypot(p.x(), p.y()));
  return d;
}

bool SolidShape::contains(const Vec3& p) const { return depth(p) >= 0.0; }

double SolidShape::distance_outside(const Vec3& p) const {
  if (kind == MediaKind::Sphere) return std::max(0.0, p.norm() - 0.5 * diameter);
  if (depth(p) >= 0.0) return 0.0;
  // Dykstra's algorithm: the projection onto an intersection of convex sets.
  const Faces f = faces_of(*this);
  const int n = f.plane_count + (f.radius > 0.0 ? 1 : 0);
  std::array<Vec3, 6> y;
  for (auto& v : y) v = Vec3::Zero();
  Vec3 x = p;
  for (int iter = 0; iter < 20000; ++iter) {
    const Vec3 x_start = x;
    for (int i = 0; i < n; ++i) {
      const Vec3 v = x + y[i];
      Vec3 z = v;
      if (i < f.plane_count) {
        const double e = f.planes[i].n.dot(v) - f.planes[i].d;
        if (e > 0.0) z = v - e * f.planes[i].n;
      } else {
        const double rho = std::hypot(v.x(), v.y());
        if (rho > f.radius) {
          z.x() *= f.radius / rho;
          z.y() *= f.radius / rho;
        }
      }
      y[i] = v - z;
      x = z;
    }
    if ((x - x_start).norm() < 1e-13) break;
  }
  return (p - x).norm();
}

ShapeMassProperties shape_mass_properties(const SolidShape& s) {
  ShapeMassProperties m;
  // Second moments S = integral of p p^T dV (per unit density), about the centroid.
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  if (s.kind == MediaKind::Sphere) {
    const double r = 0.5 * s.diameter;
    m.volume = 4.0 / 3.0 * kPi * r * r * r;
    S.diagonal().setConstant(m.volume * r * r / 5.0);
  } else {
    // Cross-section area A and area moments Jx = int x^2 dA, Jy = int y^2 dA (Jxy = 0: A is
    // symmetric about the x axis; int x dA = int y dA = 0: the centroid is the origin).
    double area, jx, jy;
    if (s.kind == MediaKind::AngleCutCylinder) {
      const double r = 0.5 * s.diameter;
      area = kPi * r * r;
      jx = jy = kPi * r * r * r * r / 4.0;
    } else {
      area = kSqrt3 / 4.0 * s.edge * s.edge;
      jx = jy = area * s.edge * s.edge / 24.0;  // polar moment of the equilateral triangle A a^2 / 12
    }
    // Points are (x, y, u + t x) with (x, y) in A, u uniform in [-L/2, L/2] independently:
    // int z^2 = A L^3/12 + t^2 L Jx, int x z = t L Jx, int y z = t L Jxy = 0, int z = 0.
    const double L = s.length, t = std::tan(s.end_cut);
    m.volume = area * L;
    S(0, 0) = L * jx;
    S(1, 1) = L * jy;
    S(2, 2) = area * L * L * L / 12.0 + t * t * L * jx;
    S(0, 2) = S(2, 0) = t * L * jx;
  }
  m.centre_of_mass = Vec3::Zero();
  m.inertia = S.trace() * Eigen::Matrix3d::Identity() - S;
  m.equivalent_diameter = std::cbrt(6.0 * m.volume / kPi);

  // Principal axes. An off-diagonal part below 1e-12 of the trace counts as diagonal: the shape
  // axes are then principal (and degenerate moments keep the shape axes rather than an
  // arbitrary basis of their eigenspace).
  const Eigen::Matrix3d& I = m.inertia;
  const double off = std::abs(I(0, 1)) + std::abs(I(0, 2)) + std::abs(I(1, 2));
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vec3 moments = I.diagonal();
  if (off > 1e-12 * I.trace()) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
    const Eigen::Matrix3d V = eig.eigenvectors();
    // Assign eigenvectors to shape axes: the permutation with the largest sum of |cosines|.
    std::array<int, 3> perm = {0, 1, 2}, best = perm;
    double best_score = -1.0;
    do {
      double score = 0.0;
      for (int a = 0; a < 3; ++a) score += std::abs(V(a, perm[a]));
      if (score > best_score + 1e-12) best_score = score, best = perm;
    } while (std::next_permutation(perm.begin(), perm.end()));
    for (int a = 0; a < 3; ++a) {
      Vec3 e = V.col(best[a]);
      if (e[a] < 0.0) e = -e;
      R.col(a) = e;
      moments[a] = eig.eigenvalues()[best[a]];
    }
    if (R.determinant() < 0.0) R.col(2) = -R.col(2);  // right-handed
  }
  m.principal_moments = moments;
  m.principal_to_shape = Quat(R).normalized();
  return m;
}

std::string MediaShapeParams::where(const std::string& key) const {
  return (source.empty() ? "media '" + name + "'" : source) + "." + key;
}

void check_params(const MediaShapeParams& p) {
  auto fail = [&](const std::string& key, const std::string& value, const std::string& why) {
    throw ConfigError(p.where(key) + " = " + value + ": " + why);
  };
  const SolidShape& s = p.solid;
  auto positive_mm = [&](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(key, mm(v), "must be > 0 (mm)");
  };
  if (s.kind == MediaKind::Sphere || s.kind == MediaKind::AngleCutCylinder) positive_mm("diameter_mm", s.diameter);
  if (s.kind == MediaKind::AngleCutPrism) positive_mm("edge_mm", s.edge);
  if (s.kind != MediaKind::Sphere) {
    positive_mm("length_mm", s.length);
    const double deg = s.end_cut * 180.0 / kPi;
    std::ostringstream v;
    v << deg;
    if (!std::isfinite(deg) || deg < 0.0 || deg >= 90.0)
      fail("end_cut_deg", v.str(), "must be in [0, 90) deg (0: straight ends; 90 would cut along the axis)");
  }
  const ClumpParams& c = p.clump;
  if (c.sphere_count < 1) fail("clump.sphere_count", std::to_string(c.sphere_count), "must be >= 1");
  if (s.kind == MediaKind::Sphere && c.sphere_count != 1)
    fail("clump.sphere_count", std::to_string(c.sphere_count),
         "a sphere medium is exactly one sphere (a second sphere inside it would add nothing): set 1");
  if (s.kind == MediaKind::Sphere && c.max_protrusion != 0.0)
    fail("clump.max_protrusion_mm", mm(c.max_protrusion), "a sphere medium is its own exact clump: must be 0");
  if (!(c.max_protrusion >= 0.0) || !std::isfinite(c.max_protrusion))
    fail("clump.max_protrusion_mm", mm(c.max_protrusion), "must be >= 0 (mm)");
  if (s.kind != MediaKind::Sphere && !(c.max_protrusion <= 0.25 * s.max_inscribed_radius()))
    fail("clump.max_protrusion_mm", mm(c.max_protrusion),
         "must be at most a quarter of the largest inscribed radius (" + mm(0.25 * s.max_inscribed_radius()) + " mm)");
  if (!(c.min_radius_fraction > 0.0 && c.min_radius_fraction <= 1.0)) {
    std::ostringstream v;
    v << c.min_radius_fraction;
    fail("clump.min_radius_fraction", v.str(), "must be in (0, 1]");
  }
}

MediaShape make_media_shape(const MediaShapeParams& params) {
  check_params(params);
  MediaShape m;
  m.params = params;
  m.mass = shape_mass_properties(params.solid);
  m.shape_spheres = build_clump(params);
  const Eigen::Matrix3d Rt = m.mass.principal_to_shape.toRotationMatrix().transpose();
  for (const SphereSpec& s : m.shape_spheres)
    m.spheres.push_back({Rt * (s.offset - m.mass.centre_of_mass), s.radius});
  return m;
}

BodySpec make_media_body(const MediaShape& shape, int material, double density, const Vec3& position,
                         const Quat& orientation) {
  if (!(density > 0.0)) throw ConfigError(shape.params.where("density") + ": must be > 0");
  BodySpec b;
  b.spheres = shape.spheres;
  b.material = material;
  b.mass = density * shape.mass.volume;
  b.inertia = density * shape.mass.principal_moments;
  b.stiffness_length = shape.mass.equivalent_diameter;
  const Quat q = orientation.normalized();
  b.position = position + q * shape.mass.centre_of_mass;
  b.orientation = (q * shape.mass.principal_to_shape).normalized();
  return b;
}

long media_count_for_mass(const MediaShape& shape, double density, double total_mass) {
  if (!(density > 0.0)) throw ConfigError(shape.params.where("density") + ": must be > 0");
  if (!(total_mass >= 0.0)) throw ConfigError(shape.params.where("total_mass") + ": must be >= 0");
  return std::lround(total_mass / (density * shape.mass.volume));
}

}  // namespace vf::dem
