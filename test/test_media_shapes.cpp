// The three media shapes (SPEC section 3): exact mass properties of the true solids, the clumps
// that stand in for them and their quality limits in config/media.yaml, the number of bodies in
// 30 kg, refusal of bad shape parameters, and torque-free rotation of an asymmetric clump body.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "virtual_finishing/dem/clump_builder.hpp"
#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/media_config.hpp"
#include "virtual_finishing/dem/media_shape.hpp"
#include "virtual_finishing/dem/simulation.hpp"

using namespace vf::dem;
namespace fs = std::filesystem;

namespace {

const std::string kMedia = std::string(VF_SOURCE_DIR) + "/config/media.yaml";
const std::string kMaterials = std::string(VF_SOURCE_DIR) + "/config/materials.yaml";
constexpr double kDensity = 2520.0;  // kg/m^3, ceramic (SPEC 2)
constexpr double kSqrt3 = 1.7320508075688772;

MediaShapeParams params(MediaKind kind, double size, double length, double cut_deg, int count,
                        double protrusion = 0.0) {
  MediaShapeParams p;
  p.name = media_kind_name(kind);
  p.solid.kind = kind;
  (kind == MediaKind::AngleCutPrism ? p.solid.edge : p.solid.diameter) = size;
  p.solid.length = length;
  p.solid.end_cut = cut_deg * kPi / 180.0;
  p.clump.sphere_count = count;
  p.clump.max_protrusion = protrusion;
  return p;
}

// The media types of config/media.yaml, loaded (and their clumps measured) once.
const std::vector<MediaType>& media() {
  static const std::vector<MediaType> m = load_media(kMedia, [](const std::string& line) {
    std::printf("  %s\n", line.c_str());
  });
  return m;
}

const MediaType& medium(const std::string& name) {
  for (const MediaType& m : media())
    if (m.name == name) return m;
  throw std::runtime_error("no media type " + name);
}

// Monte Carlo volume, centre of mass and inertia (per unit density) of a solid from its point
// test, with a fixed seed: an independent check of the analytic formulas.
struct Integrated {
  double volume;
  Vec3 com;
  Eigen::Matrix3d inertia;  // about the origin... shifted to the COM below
};

Integrated integrate(const SolidShape& s, int n) {
  Vec3 lo, hi;
  s.bounds(lo, hi);
  const Vec3 ext = hi - lo;
  std::mt19937_64 rng(12345u);
  auto u = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  long inside = 0;
  Vec3 sum = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 p = lo + Vec3(u() * ext.x(), u() * ext.y(), u() * ext.z());
    if (!s.contains(p)) continue;
    ++inside;
    sum += p;
    second += p * p.transpose();
  }
  const double box = ext.prod(), dv = box / n;
  Integrated r;
  r.volume = inside * dv;
  r.com = sum / double(inside);
  const Eigen::Matrix3d S = second * dv - r.volume * r.com * r.com.transpose();
  r.inertia = S.trace() * Eigen::Matrix3d::Identity() - S;
  return r;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("vf_media_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// The message of the ConfigError thrown by f ("" if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ------------------------------------------------------------------ true solids, analytic

TEST(MediaShapes, SphereBodyIsAnalytic) {
  const MediaShape s = make_media_shape(params(MediaKind::Sphere, 0.010, 0.0, 0.0, 1));
  const BodySpec b = make_media_body(s, 0, kDensity, Vec3(1, 2, 3));
  const double r = 0.005, m = kDensity * 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(b.mass, m, 1e-15);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(b.inertia[a], 0.4 * m * r * r, 1e-18);
  ASSERT_EQ(b.spheres.size(), 1u);
  EXPECT_DOUBLE_EQ(b.spheres[0].radius, r);
  EXPECT_EQ(b.spheres[0].offset, Vec3::Zero());
  EXPECT_DOUBLE_EQ(b.stiffness_length, 0.010);
  EXPECT_EQ(b.position, Vec3(1, 2, 3));
  // The same as the engine's own solid sphere.
  const BodySpec ref = solid_sphere(r, kDensity, 0, Vec3(1, 2, 3));
  EXPECT_NEAR(b.mass, ref.mass, 1e-15);
  EXPECT_NEAR(b.inertia.x(), ref.inertia.x(), 1e-18);
}

TEST(MediaShapes, StraightCylinderIsAnalytic) {
  const double r = 0.0035, L = 0.015;
  const MediaShape s = make_media_shape(params(MediaKind::AngleCutCylinder, 2 * r, L, 0.0, 10, 0.25e-3));
  const BodySpec b = make_media_body(s, 0, kDensity, Vec3::Zero());
  const double m = kDensity * kPi * r * r * L;
  EXPECT_NEAR(b.mass / m, 1.0, 1e-12);
  // Principal frame = shape frame: z the axis.
  EXPECT_NEAR(b.inertia.x() / (m * (3 * r * r + L * L) / 12.0), 1.0, 1e-12);
  EXPECT_NEAR(b.inertia.y() / (m * (3 * r * r + L * L) / 12.0), 1.0, 1e-12);
  EXPECT_NEAR(b.inertia.z() / (m * r * r / 2.0), 1.0, 1e-12);
  EXPECT_TRUE(s.mass.principal_to_shape.isApprox(Quat::Identity(), 1e-14));
  EXPECT_NEAR(b.stiffness_length, std::cbrt(6.0 * kPi * r * r * L / kPi), 1e-15);
}

TEST(MediaShapes, StraightPrismIsAnalytic) {
  const double a = 0.010, L = 0.015;
  const MediaShape s = make_media_shape(params(MediaKind::AngleCutPrism, a, L, 0.0, 12, 0.3e-3));
  const BodySpec b = make_media_body(s, 0, kDensity, Vec3::Zero());
  const double m = kDensity * kSqrt3 / 4.0 * a * a * L;
  EXPECT_NEAR(b.mass / m, 1.0, 1e-12);
  // Equilateral triangle: polar area moment A a^2 / 12, so I_axis = m a^2 / 12 and
  // I_transverse = m (a^2 / 24 + L^2 / 12) about both transverse axes.
  EXPECT_NEAR(b.inertia.z() / (m * a * a / 12.0), 1.0, 1e-12);
  EXPECT_NEAR(b.inertia.x() / (m * (a * a / 24.0 + L * L / 12.0)), 1.0, 1e-12);
  EXPECT_NEAR(b.inertia.y() / (m * (a * a / 24.0 + L * L / 12.0)), 1.0, 1e-12);
  EXPECT_TRUE(s.mass.principal_to_shape.isApprox(Quat::Identity(), 1e-14));
}

TEST(MediaShapes, ParallelEndCutsKeepVolumeAndCentre) {
  for (MediaKind kind : {MediaKind::AngleCutCylinder, MediaKind::AngleCutPrism}) {
    const double size = kind == MediaKind::AngleCutCylinder ? 0.007 : 0.010;
    const ShapeMassProperties straight = shape_mass_properties(params(kind, size, 0.015, 0.0, 1).solid);
    for (double cut : {15.0, 30.0, 60.0}) {
      SCOPED_TRACE(std::string(media_kind_name(kind)) + " cut " + std::to_string(cut));
      const SolidShape solid = params(kind, size, 0.015, cut, 1).solid;
      const ShapeMassProperties m = shape_mass_properties(solid);
      // Cavalieri: every slice along the axis has the same area, so V = A L for every cut.
      EXPECT_NEAR(m.volume / straight.volume, 1.0, 1e-14);
      EXPECT_EQ(m.centre_of_mass, Vec3::Zero());
      // Independent check by Monte Carlo (1e6 points, fixed seed): volume, COM at the centre, inertia.
      const Integrated mc = integrate(solid, 1000000);
      EXPECT_NEAR(mc.volume / m.volume, 1.0, 5e-3);
      EXPECT_LT(mc.com.norm(), 0.01 * size);
      EXPECT_LT((mc.inertia - m.inertia).norm() / m.inertia.norm(), 5e-3);
      // The cut tilts the long axis: a product of inertia -int xz dV < 0, the y axis stays principal.
      EXPECT_LT(m.inertia(0, 2), 0.0);
      EXPECT_EQ(m.inertia(0, 1), 0.0);
      EXPECT_EQ(m.inertia(1, 2), 0.0);
    }
  }
}

TEST(MediaShapes, PrincipalFrameIsRightHandedAndInertiaPositiveDefinite) {
  for (const MediaType& t : media()) {
    SCOPED_TRACE(t.name);
    const ShapeMassProperties& m = t.shape.mass;
    const Eigen::Matrix3d R = m.principal_to_shape.toRotationMatrix();
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_GT(m.principal_moments.minCoeff(), 0.0);
    // Triangle inequality of the principal moments (a real mass distribution).
    const Vec3& I = m.principal_moments;
    EXPECT_LE(I.x(), I.y() + I.z());
    EXPECT_LE(I.y(), I.x() + I.z());
    EXPECT_LE(I.z(), I.x() + I.y());
    // R diag(I) R^T is the inertia tensor of the shape frame.
    EXPECT_LT((R * I.asDiagonal() * R.transpose() - m.inertia).norm(), 1e-9 * m.inertia.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.inertia);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // The long axis stays the body's z axis (smallest moment) and is nearly the shape's z.
    if (t.shape.params.solid.kind != MediaKind::Sphere) {
      EXPECT_LT(I.z(), std::min(I.x(), I.y()));
      EXPECT_GT(R(2, 2), 0.95);
    }
  }
}

TEST(MediaShapes, DistanceToTheSolidIsExact) {
  // Points straight out of a face, an edge and a corner, along a direction in the normal cone:
  // their distance to the solid is the distance moved.
  const SolidShape prism = params(MediaKind::AngleCutPrism, 0.010, 0.015, 30.0, 1).solid;
  const double r_in = 0.010 / (2.0 * kSqrt3), t = std::tan(kPi / 6.0), d = 0.5e-3;
  const Vec3 n_top(-std::sin(kPi / 6.0), 0.0, std::cos(kPi / 6.0));
  const Vec3 n_side(0.5, 0.5 * kSqrt3, 0.0), n_side2(0.5, -0.5 * kSqrt3, 0.0);
  const Vec3 apex_mid(2.0 * r_in, 0.0, t * 2.0 * r_in);            // on the apex edge, mid-length
  const Vec3 apex_top(2.0 * r_in, 0.0, 0.0075 + t * 2.0 * r_in);   // the sharpest corner
  const Vec3 face_mid(-r_in, 0.0, -t * r_in);                      // centre of the base face
  EXPECT_TRUE(prism.contains(apex_top - Vec3(1e-9, 0, 1e-9)));
  EXPECT_FALSE(prism.contains(apex_top + Vec3(0, 0, 1e-9)));
  EXPECT_NEAR(prism.distance_outside(face_mid + d * Vec3(-1, 0, 0)), d, 1e-12);
  EXPECT_NEAR(prism.distance_outside(apex_mid + d * Vec3(1, 0, 0)), d, 1e-12);
  const Vec3 corner_dir = (n_top + n_side + n_side2).normalized();
  EXPECT_NEAR(prism.distance_outside(apex_top + d * corner_dir), d, 1e-10);
  EXPECT_NEAR(prism.depth(Vec3::Zero()), std::min(r_in, 0.0075 * std::cos(kPi / 6.0)), 1e-15);
  EXPECT_EQ(prism.distance_outside(Vec3::Zero()), 0.0);
  // Cylinder: out of the acute rim of the top cut (at +x) along the bisector of its two normals.
  const SolidShape cyl = params(MediaKind::AngleCutCylinder, 0.007, 0.015, 30.0, 1).solid;
  const Vec3 tip(0.0035, 0.0, 0.0075 + t * 0.0035);
  EXPECT_NEAR(cyl.distance_outside(tip + d * (n_top + Vec3(1, 0, 0)).normalized()), d, 1e-10);
  EXPECT_TRUE(cyl.contains(tip - 1e-9 * (n_top + Vec3(1, 0, 0)).normalized()));
  EXPECT_NEAR(cyl.depth(Vec3::Zero()), 0.0035, 1e-15);
}

// ------------------------------------------------------------------ clumps

TEST(MediaShapes, ConfigHasTheSpecShapes) {
  ASSERT_EQ(media().size(), 3u);
  const MediaType& g = medium("RS 11 G");
  const MediaType& zs = medium("RS 07/15 ZS");
  const MediaType& s = medium("RS 10/15 S");
  EXPECT_EQ(g.shape.params.solid.kind, MediaKind::Sphere);
  EXPECT_DOUBLE_EQ(g.shape.params.solid.diameter, 0.010);
  EXPECT_EQ(zs.shape.params.solid.kind, MediaKind::AngleCutCylinder);
  EXPECT_DOUBLE_EQ(zs.shape.params.solid.diameter, 0.007);
  EXPECT_DOUBLE_EQ(zs.shape.params.solid.length, 0.015);
  EXPECT_NEAR(zs.shape.params.solid.end_cut, kPi / 6.0, 1e-15);
  EXPECT_EQ(s.shape.params.solid.kind, MediaKind::AngleCutPrism);
  EXPECT_DOUBLE_EQ(s.shape.params.solid.edge, 0.010);
  EXPECT_DOUBLE_EQ(s.shape.params.solid.length, 0.015);
  for (const MediaType& t : media()) EXPECT_EQ(t.material, "ceramic");
  for (const MediaType& t : media()) std::printf("  %s\n", describe_mass(t, kDensity).c_str());
}

TEST(MediaShapes, DefaultClumpsMeetTheirConfigLimits) {
  for (const MediaType& t : media()) {
    SCOPED_TRACE(t.name);
    const ClumpQuality& q = t.quality;
    const ClumpParams& c = t.shape.params.clump;
    EXPECT_EQ(q.sphere_count, c.sphere_count);
    EXPECT_LE(std::abs(q.volume_error), t.limits.max_volume_error);
    EXPECT_LE(q.surface_distance, t.limits.max_surface_distance);
    // The Monte Carlo estimate is converged well below the limits (about 0.05 %).
    EXPECT_LT(q.volume_error_sigma, 1e-3);
    // No sphere pokes out of the true solid more than the stated protrusion (sampling accuracy).
    EXPECT_LE(q.max_protrusion, c.max_protrusion + 1e-6);
    // Spheres are no smaller than the stated minimum; the clump's spheres are the same in both frames.
    ASSERT_EQ(t.shape.spheres.size(), t.shape.shape_spheres.size());
    const SolidShape& solid = t.shape.params.solid;
    const Eigen::Matrix3d R = t.shape.mass.principal_to_shape.toRotationMatrix();
    for (std::size_t i = 0; i < t.shape.spheres.size(); ++i) {
      const SphereSpec& p = t.shape.spheres[i];
      const SphereSpec& s = t.shape.shape_spheres[i];
      if (solid.kind != MediaKind::Sphere) {
        EXPECT_GE(s.radius, c.min_radius_fraction * solid.max_inscribed_radius() - 1e-12);
      }
      // Every centre inside the solid, its sphere at most max_protrusion beyond the nearest face.
      EXPECT_GE(solid.depth(s.offset), s.radius - c.max_protrusion - 1e-12);
      EXPECT_LT((t.shape.mass.centre_of_mass + R * p.offset - s.offset).norm(), 1e-15);
      EXPECT_EQ(p.radius, s.radius);
    }
  }
  const ClumpQuality& g = medium("RS 11 G").quality;
  EXPECT_EQ(g.volume_error, 0.0);
  EXPECT_LT(g.surface_distance, 1e-12);
}

// The quality figures the limits above are checked against, on clumps whose errors are known: a
// 10 mm sphere approximated by a sphere of 0.8 of its radius (volume 0.512, every surface 1 mm
// apart) and by one of its own size moved by 1 mm (no volume error, 1 mm apart at two points).
TEST(MediaShapes, ClumpQualityIsExactWhereTheErrorIsKnown) {
  const MediaShape exact = make_media_shape(params(MediaKind::Sphere, 0.010, 0.0, 0.0, 1));
  MediaShape shrunk = exact;
  shrunk.shape_spheres[0].radius = 0.004;
  const ClumpQuality small = clump_quality(shrunk);
  EXPECT_NEAR(small.volume_error, 0.512 - 1.0, 3.0 * small.volume_error_sigma);
  EXPECT_NEAR(small.surface_distance, 0.001, 1e-9);
  MediaShape moved = exact;
  moved.shape_spheres[0].offset = Vec3(0.0, 0.0, 0.001);
  const ClumpQuality off = clump_quality(moved);
  EXPECT_NEAR(off.volume_error, 0.0, 3.0 * off.volume_error_sigma);
  EXPECT_NEAR(off.surface_distance, 0.001, 1e-5);
  EXPECT_NEAR(off.max_protrusion, 0.001, 1e-5);
}

TEST(MediaShapes, ClumpIsDeterministic) {
  const MediaShapeParams p = medium("RS 10/15 S").shape.params;
  const MediaShape again = make_media_shape(p);
  ASSERT_EQ(again.spheres.size(), medium("RS 10/15 S").shape.spheres.size());
  for (std::size_t i = 0; i < again.spheres.size(); ++i) {
    EXPECT_EQ(again.spheres[i].offset, medium("RS 10/15 S").shape.spheres[i].offset);
    EXPECT_EQ(again.spheres[i].radius, medium("RS 10/15 S").shape.spheres[i].radius);
  }
}

TEST(MediaShapes, BodyPlacesTheClumpInTheShapeOrientation) {
  const MediaShape& s = medium("RS 07/15 ZS").shape;
  const Quat q(Eigen::AngleAxisd(0.7, Vec3(1, 2, -0.5).normalized()));
  const Vec3 x(0.1, -0.2, 0.3);
  const BodySpec b = make_media_body(s, 0, kDensity, x, q);
  for (std::size_t i = 0; i < b.spheres.size(); ++i) {
    const Vec3 world = b.position + b.orientation * b.spheres[i].offset;
    EXPECT_LT((world - (x + q * s.shape_spheres[i].offset)).norm(), 1e-15);
  }
  // World inertia tensor = the true shape's, turned by q.
  const Eigen::Matrix3d Rb = b.orientation.toRotationMatrix();
  const Eigen::Matrix3d world = Rb * b.inertia.asDiagonal() * Rb.transpose();
  const Eigen::Matrix3d expect = kDensity * q.toRotationMatrix() * s.mass.inertia * q.toRotationMatrix().transpose();
  EXPECT_LT((world - expect).norm(), 1e-9 * expect.norm());
  EXPECT_DOUBLE_EQ(b.mass, kDensity * s.mass.volume);
}

// ------------------------------------------------------------------ 30 kg

TEST(MediaShapes, CountFor30kg) {
  // 10 mm spheres at 2520 kg/m^3: m = 2520 x pi/6 x (0.01 m)^3 = 1.31947e-3 kg, 30 kg / m = 22736.4.
  const double m_sphere = 2520.0 * kPi / 6.0 * 1e-6;
  EXPECT_NEAR(m_sphere, 1.319469e-3, 1e-9);
  EXPECT_EQ(media_count_for_mass(medium("RS 11 G").shape, kDensity, 30.0), 22736);
  // Cylinder: pi (3.5 mm)^2 x 15 mm = 577.27 mm^3, 1.4547 g -> 20622.6; prism: sqrt(3)/4 (10 mm)^2 x 15 mm
  // = 649.52 mm^3, 1.6368 g -> 18329.3 (parallel cuts keep the volume).
  const double v_cyl = kPi * 3.5e-3 * 3.5e-3 * 15e-3, v_prism = kSqrt3 / 4.0 * 1e-4 * 15e-3;
  EXPECT_EQ(media_count_for_mass(medium("RS 07/15 ZS").shape, kDensity, 30.0), std::lround(30.0 / (kDensity * v_cyl)));
  EXPECT_EQ(media_count_for_mass(medium("RS 10/15 S").shape, kDensity, 30.0), std::lround(30.0 / (kDensity * v_prism)));
  EXPECT_EQ(media_count_for_mass(medium("RS 07/15 ZS").shape, kDensity, 30.0), 20623);
  EXPECT_EQ(media_count_for_mass(medium("RS 10/15 S").shape, kDensity, 30.0), 18329);
  for (const MediaType& t : media())
    std::printf("  30 kg of %s: %ld bodies, %ld spheres\n", t.name.c_str(),
                media_count_for_mass(t.shape, kDensity, 30.0),
                media_count_for_mass(t.shape, kDensity, 30.0) * static_cast<long>(t.shape.spheres.size()));
  // The density comes from materials.yaml.
  const MaterialTable mt = load_materials(kMaterials);
  EXPECT_DOUBLE_EQ(mt.material(mt.id(medium("RS 11 G").material)).density, kDensity);
}

// ------------------------------------------------------------------ bad parameters

namespace {

const char* kGood = R"(media:
  - name: ball
    material: ceramic
    shape: sphere
    diameter_mm: 10.0
    clump: {sphere_count: 1}
    limits: {max_volume_error_percent: 1, max_surface_distance_mm: 0.1}
  - name: rod
    material: ceramic
    shape: cylinder
    diameter_mm: 7.0
    length_mm: 15.0
    end_cut_deg: 30.0
    clump: {sphere_count: 10, max_protrusion_mm: 0.25}
    limits: {max_volume_error_percent: 5, max_surface_distance_mm: 1.8}
)";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const std::size_t at = s.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in the test config");
  return s.replace(at, from.size(), to);
}

std::string load_error(const std::string& file, const std::string& text) {
  const std::string path = write_temp(file, text);
  return error_of([&] { load_media(path); });
}

}  // namespace

TEST(MediaShapes, GoodTestConfigLoads) {
  const std::string path = write_temp("good.yaml", kGood);
  EXPECT_EQ(load_media(path).size(), 2u);
  EXPECT_EQ(load_media_type(path, "rod").shape.spheres.size(), 10u);
  EXPECT_NE(error_of([&] { load_media_type(path, "cube"); }).find("known: 'ball', 'rod'"), std::string::npos);
}

TEST(MediaShapes, BadParametersAreRefusedNamingFileAndKey) {
  struct Case {
    std::string from, to, key, why;
  };
  const std::vector<Case> cases = {
      {"length_mm: 15.0", "length_mm: 0", "media[1].length_mm", "must be > 0"},
      {"length_mm: 15.0", "length_mm: -3", "media[1].length_mm", "must be > 0"},
      {"diameter_mm: 7.0", "diameter_mm: 0", "media[1].diameter_mm", "must be > 0"},
      {"diameter_mm: 10.0", "diameter_mm: 0.0", "media[0].diameter_mm", "must be > 0"},
      {"end_cut_deg: 30.0", "end_cut_deg: 90", "media[1].end_cut_deg", "[0, 90)"},
      {"end_cut_deg: 30.0", "end_cut_deg: 120", "media[1].end_cut_deg", "[0, 90)"},
      {"end_cut_deg: 30.0", "end_cut_deg: -5", "media[1].end_cut_deg", "[0, 90)"},
      {"sphere_count: 10", "sphere_count: 0", "media[1].clump.sphere_count", "must be >= 1"},
      {"sphere_count: 10", "sphere_count: 2.5", "media[1].clump.sphere_count", "whole number"},
      {"sphere_count: 1}", "sphere_count: 2}", "media[0].clump.sphere_count", "exactly one sphere"},
      {"sphere_count: 10", "sphere_count: 1000", "media[1].clump.sphere_count", "can be placed"},
      {"max_protrusion_mm: 0.25", "max_protrusion_mm: 2", "media[1].clump.max_protrusion_mm", "quarter"},
      {"shape: cylinder", "shape: cube", "media[1].shape", "sphere, cylinder or prism"},
      {"length_mm: 15.0", "length_mm: 5000", "media[1].length_mm", "too long"},
      {"sphere_count: 1}", "sphere_count: 1, max_protrusion_mm: 0.1}", "media[0].clump.max_protrusion_mm", "must be 0"},
      {"length_mm: 15.0", "lenght_mm: 15.0", "media[1].lenght_mm", "unknown key"},
      {"max_surface_distance_mm: 1.8", "max_surface_distance_mm: 0.2", "media[1].limits", "misses its quality limits"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    const std::string msg = load_error("bad.yaml", with(c.from, c.to));
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.why), std::string::npos) << msg;
  }
  // Too many spheres: the message says how many can be placed and why.
  const std::string many = load_error("bad.yaml", with("sphere_count: 10", "sphere_count: 1000"));
  EXPECT_NE(many.find("only "), std::string::npos) << many;
  EXPECT_NE(many.find("0.1 % of the volume"), std::string::npos) << many;
  std::printf("  e.g. %s\n", many.c_str());
  // Also from code (no file): the message names the media type and the key.
  const std::string code = error_of([] { make_media_shape(params(MediaKind::AngleCutPrism, 0.01, 0.0, 30.0, 5)); });
  EXPECT_NE(code.find("media 'prism'.length_mm"), std::string::npos) << code;
  const std::string steep = error_of([] { make_media_shape(params(MediaKind::AngleCutCylinder, 0.007, 0.015, 89.99, 5)); });
  EXPECT_NE(steep.find("media 'cylinder'.length_mm"), std::string::npos) << steep;
  EXPECT_NE(steep.find("too steeply cut"), std::string::npos) << steep;
}

// ------------------------------------------------------------------ torque-free rotation

namespace {

struct Spin {
  double energy_error = 0.0;    // max |E - E0| / E0
  double momentum_error = 0.0;  // max |L - L0| / |L0|, world frame
  double turns = 0.0;           // how far the body turned (revolutions of the first axis)
};

// One free body (no gravity, no walls) spinning for `steps` steps.
Spin spin(BodySpec body, const Vec3& omega_body, long steps) {
  MaterialTable t;
  const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
  t.set_pair(c, c, {0.41, 0.72, 0.0, 0.0});
  Settings s;
  s.gravity = Vec3::Zero();
  s.threads = 1;
  body.material = c;
  body.orientation = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized())) * body.orientation;
  body.angular_velocity = body.orientation * omega_body;
  Simulation sim(t, s);
  sim.add_body(body);
  sim.initialize();
  auto momentum = [&] {
    const BodyStore& b = sim.bodies();
    const Eigen::Matrix3d R = b.orientation[0].toRotationMatrix();
    return Vec3(R * b.inertia[0].asDiagonal() * R.transpose() * b.angular_velocity[0]);
  };
  const double e0 = sim.kinetic_energy();
  const Vec3 l0 = momentum();
  Spin r;
  double angle = 0.0;
  for (long i = 0; i < steps; ++i) {
    sim.step();
    angle += sim.bodies().angular_velocity[0].norm() * sim.timestep();
    if (i % 50 == 0 || i == steps - 1) {
      r.energy_error = std::max(r.energy_error, std::abs(sim.kinetic_energy() - e0) / e0);
      r.momentum_error = std::max(r.momentum_error, (momentum() - l0).norm() / l0.norm());
    }
  }
  r.turns = angle / (2.0 * kPi);
  std::printf("  %ld steps of %.3g s: %.0f turns, energy error %.2e, angular momentum error %.2e\n", steps,
              sim.timestep(), r.turns, r.energy_error, r.momentum_error);
  return r;
}

}  // namespace

TEST(MediaShapes, TorqueFreeAsymmetricBodyConservesEnergyAndMomentum) {
  // The prism clump with distinct principal moments 1 : 2 : 3 (the media's own two transverse
  // moments are within 2 % of each other, nearly a symmetric top, so exaggerate the asymmetry).
  BodySpec b = make_media_body(medium("RS 10/15 S").shape, 0, kDensity, Vec3::Zero());
  const double i0 = b.inertia.minCoeff();
  b.inertia = Vec3(3.0 * i0, 2.0 * i0, 1.0 * i0);  // x: major axis, y: intermediate, z: minor
  constexpr long kSteps = 100000;
  // Stable spin about the major axis with a perturbation (the axis wobbles, L stays put).
  const Spin major = spin(b, Vec3(100.0, 5.0, 5.0), kSteps);
  EXPECT_LT(major.energy_error, 1e-3);
  EXPECT_LT(major.momentum_error, 1e-3);
  EXPECT_GT(major.turns, 10.0);
  // A generic spin: all three components, tumbling.
  const Spin generic = spin(b, Vec3(40.0, 60.0, 80.0), kSteps);
  EXPECT_LT(generic.energy_error, 1e-3);
  EXPECT_LT(generic.momentum_error, 1e-3);
  // The media body itself with its true inertia, generic spin (shorter: a near-symmetric top).
  const BodySpec prism = make_media_body(medium("RS 10/15 S").shape, 0, kDensity, Vec3::Zero());
  const Spin media_spin = spin(prism, Vec3(40.0, 60.0, 80.0), kSteps / 5);
  EXPECT_LT(media_spin.energy_error, 1e-3);
  EXPECT_LT(media_spin.momentum_error, 1e-3);
}
