// The roughness predictor (SPEC 8 and 9): surface grids on the workpiece meshes, contact
// intensity I_c = sum W_c / (dt_c A_c), the power law dRa(I_c), the x_w profile, the refit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <random>
#include <unistd.h>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/predict/intensity_map.hpp"
#include "virtual_finishing/predict/pairs_csv.hpp"
#include "virtual_finishing/predict/polygon_clip.hpp"
#include "virtual_finishing/predict/power_law_fit.hpp"
#include "virtual_finishing/predict/predictor_config.hpp"
#include "virtual_finishing/predict/profile.hpp"

using namespace vf::predict;
using vf::dem::ConfigError;
using vf::dem::TriangleMesh;
using vf::dem::Vec3;

namespace {

const std::string kRoot = VF_SOURCE_DIR;
const std::string kConfig = kRoot + "/config/predictor.yaml";
constexpr double kMm = 1e-3;
// assimp loads STL vertices in single precision: +-10 mm becomes +-9.99999978 mm, so areas and
// positions from the real meshes hold to about 1e-6 relative (exact on make_mesh geometry).
constexpr double kFloat = 1e-6;

TriangleMesh workpiece(const char* variant) { return vf::dem::load_stl(kRoot + "/meshes/workpiece_" + std::string(variant) + ".stl", {}); }

// A flat rectangle [0, a] x [0, b] at z = 0 (two triangles, normal +z), region "face".
TriangleMesh rectangle(double a, double b) {
  return vf::dem::make_mesh("rect", {Vec3(0, 0, 0), Vec3(a, 0, 0), Vec3(a, b, 0), Vec3(0, b, 0)}, {{0, 1, 2}, {0, 2, 3}},
                            {0, 0}, {"face"});
}

// A temporary file removed at the end of the test.
struct TempFile {
  explicit TempFile(const std::string& name, const std::string& text = "")
      : path((std::filesystem::temp_directory_path() / ("vf_predict_" + std::to_string(getpid()) + "_" + name)).string()) {
    if (!text.empty()) std::ofstream(path) << text;
  }
  ~TempFile() { std::filesystem::remove(path); }
  std::string path;
};

SurfaceContact contact(const std::string& region, const Vec3& p, double work_loading, double work_total = 0.0) {
  SurfaceContact c;
  c.region = region;
  c.point = p;
  c.work_loading = work_loading;
  c.work_total = work_total;
  return c;
}

// Point on the measured face (z = +10 mm) at body x, y in mm.
Vec3 on_face(double x_mm, double y_mm) { return Vec3(x_mm * kMm, y_mm * kMm, 10.0 * kMm); }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(SurfaceGrid, MeasuredFaceOfWorkpieceAIs20By20CellsOf1Mm2) {
  const SurfaceGrid g = SurfaceGrid::from_region(workpiece("a"), "measured_face", 1 * kMm);
  ASSERT_EQ(g.columns(), 20);
  ASSERT_EQ(g.rows(), 20);
  EXPECT_NEAR(g.normal().z(), 1.0, 1e-12);
  EXPECT_NEAR(g.u_axis().x(), 1.0, 1e-12);  // u = body x, so the column index follows x_w
  EXPECT_NEAR(g.v_axis().y(), 1.0, 1e-12);
  EXPECT_NEAR(g.origin().x(), -10 * kMm, kFloat * kMm);  // x_w = 0 at the -x edge
  EXPECT_NEAR(g.origin().z(), 10 * kMm, kFloat * kMm);
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.columns(); ++c) EXPECT_NEAR(g.cell_area(c, r), 1e-6, kFloat * 1e-6) << c << "," << r;
  EXPECT_NEAR(g.total_area(), 4e-4, kFloat * 4e-4);

  const double tol = 5 * kMm;
  EXPECT_EQ(g.cell_of(on_face(-9.5, 0.3), tol), g.index(0, 10));
  EXPECT_EQ(g.cell_of(on_face(9.5, -9.7), tol), g.index(19, 0));
  EXPECT_EQ(g.cell_of(on_face(-6.5, 9.9) + Vec3(0, 0, -3 * kMm), tol), g.index(3, 19));  // sunk 3 mm: counted
  EXPECT_EQ(g.cell_of(on_face(0.2, 0.2) + Vec3(0, 0, 50 * kMm), tol), -1);             // far off the plane
  EXPECT_EQ(g.cell_of(on_face(0.2, 0.2) + Vec3(0, 0, -6 * kMm), tol), -1);             // inside the cube
  EXPECT_EQ(g.cell_of(on_face(10.5, 0.2), tol), g.index(19, 10));  // just beyond the edge: the edge cell
  EXPECT_EQ(g.cell_of(on_face(20.0, 0.2), tol), -1);               // 10 mm beyond it: not on the face
  EXPECT_EQ(g.cell_of(Vec3(NAN, 0, 0), tol), -1);
}

TEST(SurfaceGrid, MeasuredFaceOfWorkpieceBIsMappedAndItsChannelWallsAreRefused) {
  const TriangleMesh b = workpiece("b");
  const SurfaceGrid g = SurfaceGrid::from_region(b, "measured_face", 1 * kMm);
  EXPECT_EQ(g.columns(), 20);
  EXPECT_EQ(g.rows(), 20);
  EXPECT_NEAR(g.total_area(), 4e-4, kFloat * 4e-4);
  EXPECT_THROW(SurfaceGrid::from_region(b, "channel", 1 * kMm), ConfigError);
}

TEST(SurfaceGrid, EdgeCellsOfAFaceThatIsNotAWholeNumberOfCellsHaveTheClippedArea) {
  const SurfaceGrid g = SurfaceGrid::from_region(rectangle(2.5 * kMm, 1.5 * kMm), "face", 1 * kMm);
  ASSERT_EQ(g.columns(), 3);
  ASSERT_EQ(g.rows(), 2);
  const double mm2 = kMm * kMm;
  EXPECT_NEAR(g.cell_area(0, 0), 1.0 * mm2, 1e-18);
  EXPECT_NEAR(g.cell_area(2, 0), 0.5 * mm2, 1e-18);
  EXPECT_NEAR(g.cell_area(0, 1), 0.5 * mm2, 1e-18);
  EXPECT_NEAR(g.cell_area(2, 1), 0.25 * mm2, 1e-18);
  EXPECT_NEAR(g.total_area(), 3.75 * mm2, 1e-18);
}

TEST(SurfaceGrid, TriangleCellsHaveTheTriangleAreaAndEmptyCellsAreNotSurface) {
  // Right triangle with 2 mm legs in the plane z = 1 mm: cells (0,0) full, (1,0) and (0,1) half, (1,1) empty.
  const TriangleMesh m = vf::dem::make_mesh(
      "tri", {Vec3(0, 0, kMm), Vec3(2 * kMm, 0, kMm), Vec3(0, 2 * kMm, kMm)}, {{0, 1, 2}});
  const SurfaceGrid g = SurfaceGrid::from_region(m, "tri", 1 * kMm);
  ASSERT_EQ(g.columns(), 2);
  ASSERT_EQ(g.rows(), 2);
  const double mm2 = kMm * kMm;
  EXPECT_NEAR(g.cell_area(0, 0), 1.0 * mm2, 1e-18);
  EXPECT_NEAR(g.cell_area(1, 0), 0.5 * mm2, 1e-18);
  EXPECT_NEAR(g.cell_area(0, 1), 0.5 * mm2, 1e-18);
  EXPECT_EQ(g.cell_area(1, 1), 0.0);
  EXPECT_NEAR(g.total_area(), 2.0 * mm2, 1e-18);
  EXPECT_EQ(g.cell_of(Vec3(1.7 * kMm, 1.7 * kMm, kMm), 0.1 * kMm), -1);  // empty cell, 0.7 mm from any area
  EXPECT_EQ(g.cell_of(Vec3(1.5 * kMm, 0.4 * kMm, kMm), 0.1 * kMm), g.index(1, 0));

  // A tilted triangle: the grid follows its plane and keeps its true area.
  const Vec3 a(0, 0, 0), b(3 * kMm, 0, 3 * kMm), c(0, 2.2 * kMm, 0);
  const TriangleMesh tilted = vf::dem::make_mesh("tilted", {a, b, c}, {{0, 1, 2}});
  const SurfaceGrid gt = SurfaceGrid::from_region(tilted, "tilted", 1 * kMm);
  EXPECT_NEAR(gt.total_area(), 0.5 * (b - a).cross(c - a).norm(), 1e-18);
  EXPECT_NEAR(gt.normal().dot(Vec3(-1, 0, 1).normalized()), 1.0, 1e-12);
}

TEST(SurfaceGrid, ClippingATriangleAgainstARectangle) {
  const std::array<Vec2, 3> t{Vec2(0, 0), Vec2(4, 0), Vec2(0, 4)};
  EXPECT_NEAR(triangle_area_in_rectangle(t, 0, 0, 4, 4), 8.0, 1e-12);
  EXPECT_NEAR(triangle_area_in_rectangle(t, 1, 1, 2, 2), 1.0, 1e-12);
  EXPECT_NEAR(triangle_area_in_rectangle(t, 2, 2, 3, 3), 0.0, 1e-12);
  EXPECT_NEAR(triangle_area_in_rectangle(t, 1, 2, 3, 3), 0.5, 1e-12);  // cut by the hypotenuse
  const std::array<Vec2, 3> cw{Vec2(0, 0), Vec2(0, 4), Vec2(4, 0)};
  EXPECT_NEAR(triangle_area_in_rectangle(cw, -1, -1, 1, 1), 1.0, 1e-12);
}

TEST(SurfaceGrid, NonPlanarOrUnknownRegionsAreRefusedByName) {
  const TriangleMesh a = workpiece("a");
  const std::string body = error_of([&] { SurfaceGrid::from_region(a, "body", 1 * kMm); });
  EXPECT_NE(body.find("'body'"), std::string::npos) << body;
  EXPECT_NE(body.find("not planar"), std::string::npos) << body;
  EXPECT_NE(body.find("deg off the mean normal"), std::string::npos) << body;
  const std::string unknown = error_of([&] { SurfaceGrid::from_region(a, "top", 1 * kMm); });
  EXPECT_NE(unknown.find("'top'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("measured_face"), std::string::npos) << unknown;  // lists the known regions
  // Two parallel faces 2 mm apart are not one plane.
  const TriangleMesh steps = vf::dem::make_mesh(
      "steps", {Vec3(0, 0, 0), Vec3(kMm, 0, 0), Vec3(0, kMm, 0), Vec3(5 * kMm, 0, 2 * kMm), Vec3(6 * kMm, 0, 2 * kMm),
                Vec3(5 * kMm, kMm, 2 * kMm)},
      {{0, 1, 2}, {3, 4, 5}});
  EXPECT_NE(error_of([&] { SurfaceGrid::from_region(steps, "steps", 1 * kMm); }).find("apart along the normal"),
            std::string::npos);
  // A 2 x 1 mm strip folded along x = 1 mm: each half is fold/2 off the mean normal.
  const auto folded = [](double fold_deg) {
    const double rise = kMm * std::tan(fold_deg * vf::dem::kPi / 180.0);
    return vf::dem::make_mesh("fold", {Vec3(0, 0, 0), Vec3(kMm, 0, 0), Vec3(kMm, kMm, 0), Vec3(0, kMm, 0),
                                       Vec3(2 * kMm, 0, rise), Vec3(2 * kMm, kMm, rise)},
                              {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}});
  };
  EXPECT_NO_THROW(SurfaceGrid::from_region(folded(1.5), "fold", 1 * kMm));  // 0.75 deg: planar enough
  const std::string fold = error_of([&] { SurfaceGrid::from_region(folded(3.0), "fold", 1 * kMm); });
  EXPECT_NE(fold.find("deg off the mean normal"), std::string::npos) << fold;
  EXPECT_NO_THROW(SurfaceGrid::from_region(folded(3.0), "fold", 1 * kMm, 2.0));  // a looser tolerance
}

TEST(IntensityMap, TenContactsOfOneMicrojouleInOneCellOverOneSecondGiveTenWattsPerSquareMetre) {
  const PredictorConfig cfg = load_predictor_config(kConfig);
  IntensityMap map(SurfaceGrid::from_region(workpiece("a"), "measured_face", cfg.cell_size), cfg);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(map.add(contact("measured_face", on_face(-4.5, 2.5), 1e-6, 5e-7)));
  EXPECT_FALSE(map.add(contact("body", on_face(-4.5, 2.5), 1.0)));             // other region
  EXPECT_FALSE(map.add(contact("channel", on_face(-4.5, 2.5), 1.0)));
  EXPECT_FALSE(map.add(contact("measured_face", on_face(0, 0) + Vec3(0, 0, 0.1), 1.0)));  // off the face
  EXPECT_EQ(map.accepted(), 10);
  EXPECT_EQ(map.ignored(), 2);
  EXPECT_EQ(map.off_surface(), 1);

  const int cell = map.grid().index(5, 12);
  const std::vector<double> ic = map.intensity(1.0);
  const std::vector<double> dra = map.dra_percent(1.0);
  EXPECT_EQ(map.contacts()[cell], 10);
  EXPECT_NEAR(map.work()[cell], 1e-5, 1e-18);
  EXPECT_NEAR(ic[cell], 10.0, kFloat * 10.0);
  EXPECT_NEAR(dra[cell], 61.315 * std::pow(10.0, 0.153), kFloat);
  EXPECT_NEAR(map.intensity(2.0)[cell], 5.0, kFloat * 5.0);  // twice the interval, half the intensity
  for (std::size_t i = 0; i < ic.size(); ++i)
    if (static_cast<int>(i) != cell) {
      EXPECT_EQ(ic[i], 0.0);
      EXPECT_EQ(dra[i], 0.0);  // no contact work: no roughness reduction
    }
  EXPECT_THROW(map.intensity(0.0), std::invalid_argument);

  PredictorConfig total = cfg;
  total.work = "total";
  IntensityMap map_total(SurfaceGrid::from_region(workpiece("a"), "measured_face", cfg.cell_size), total);
  for (int i = 0; i < 10; ++i) map_total.add(contact("measured_face", on_face(-4.5, 2.5), 1e-6, 5e-7));
  EXPECT_NEAR(map_total.intensity(1.0)[cell], 5.0, kFloat * 5.0);

  // Friction work counts at sliding_work_weight (0, SPEC 9, in the shipped file).
  PredictorConfig preston = cfg;
  preston.sliding_work_weight = 0.5;
  IntensityMap map_preston(SurfaceGrid::from_region(workpiece("a"), "measured_face", cfg.cell_size), preston);
  for (int i = 0; i < 10; ++i) {
    SurfaceContact slid = contact("measured_face", on_face(-4.5, 2.5), 1e-6, 5e-7);
    slid.work_sliding = 4e-6;
    map_preston.add(slid);
    map.add(slid);
  }
  EXPECT_NEAR(map_preston.intensity(1.0)[cell], 30.0, kFloat * 30.0);  // 10 x (1 + 0.5 x 4) uJ
  EXPECT_NEAR(map.intensity(1.0)[cell], 20.0, kFloat * 20.0);          // weight 0: the sliding is ignored

  map.clear();
  EXPECT_EQ(map.accepted(), 0);
  EXPECT_EQ(map.intensity(1.0)[cell], 0.0);
}

TEST(IntensityMap, MakeMapsBuildsOneMapPerConfiguredRegion) {
  PredictorConfig cfg;
  EXPECT_EQ(make_maps(workpiece("b"), cfg).size(), 1u);
  cfg.regions = {"measured_face", "channel"};
  EXPECT_THROW(make_maps(workpiece("b"), cfg), ConfigError);
}

TEST(RoughnessModel, PowerLawWithZeroAtNoWorkACapAndFlaggedExtrapolation) {
  const RoughnessModel m{PredictorConfig()};
  EXPECT_EQ(m.dra_percent(0.0), 0.0);
  EXPECT_EQ(m.ra_after_um(0.0), 17.9);
  EXPECT_NEAR(m.dra_percent(1.9), 61.315 * std::pow(1.9, 0.153), 1e-12);
  EXPECT_NEAR(m.dra_percent(9.5), 61.315 * std::pow(9.5, 0.153), 1e-12);
  EXPECT_GT(m.dra_percent(9.5), m.dra_percent(1.9));  // positive exponent: dRa rises with I_c
  EXPECT_NEAR(m.ra_after_um(9.5), 17.9 * (1 - 61.315 * std::pow(9.5, 0.153) / 100), 1e-12);
  EXPECT_EQ(m.dra_percent(1e3), 100.0);  // capped: Ra cannot go below 0
  EXPECT_EQ(m.ra_after_um(1e3), 0.0);
  EXPECT_EQ(m.range(0.0), FitRange::None);
  EXPECT_EQ(m.range(1.0), FitRange::Below);
  EXPECT_EQ(m.range(5.0), FitRange::Inside);
  EXPECT_EQ(m.range(12.0), FitRange::Above);
  EXPECT_TRUE(m.extrapolated(12.0));
  EXPECT_FALSE(m.extrapolated(5.0));
  PredictorConfig other;
  other.model = "linear";
  EXPECT_THROW(RoughnessModel{other}, std::invalid_argument);
}

TEST(Profile, WorkOnlyInColumn3GivesTheColumnMeanThereAndZeroElsewhere) {
  const PredictorConfig cfg = load_predictor_config(kConfig);
  IntensityMap map(SurfaceGrid::from_region(workpiece("a"), "measured_face", cfg.cell_size), cfg);
  // Column 3 (x_w = 3..4 mm): 2e-6 J in one cell and 6e-6 J in another; the column has 20 mm^2.
  map.add(contact("measured_face", on_face(-6.5, -9.5), 2e-6));
  map.add(contact("measured_face", on_face(-6.5, 4.5), 6e-6));
  const double interval = 15.0;
  const std::vector<ProfilePoint> p = x_w_profile(map, map.model(), interval);
  ASSERT_EQ(p.size(), 20u);
  const double expected = 8e-6 / (interval * 20e-6);
  for (int c = 0; c < 20; ++c) {
    EXPECT_NEAR(p[c].x_w, (c + 0.5) * kMm, kFloat * kMm);
    EXPECT_NEAR(p[c].area, 20e-6, kFloat * 20e-6);
    if (c == 3) {
      EXPECT_NEAR(p[c].intensity, expected, kFloat * expected);
      EXPECT_NEAR(p[c].dra_percent, 61.315 * std::pow(expected, 0.153), kFloat);
      EXPECT_EQ(p[c].contacts, 2);
      EXPECT_EQ(p[c].range, FitRange::Below);  // 0.027 W/m^2: extrapolated
    } else {
      EXPECT_EQ(p[c].intensity, 0.0);
      EXPECT_EQ(p[c].dra_percent, 0.0);
      EXPECT_EQ(p[c].ra_um, 17.9);
      EXPECT_EQ(p[c].range, FitRange::None);
    }
  }

  TempFile csv("profile.csv");
  write_profile_csv(csv.path, p);
  std::ifstream in(csv.path);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "x_w_m,intensity_W_m2,dRa_percent,Ra_um,contacts,work_J,area_m2,fit_range");
  int lines = 0;
  while (std::getline(in, line)) {
    if (lines == 3) EXPECT_NE(line.find(",2,"), std::string::npos) << line;
    if (lines == 3) EXPECT_NE(line.find("below"), std::string::npos) << line;
    ++lines;
  }
  EXPECT_EQ(lines, 20);
}

TEST(PowerLawFit, RecoversThePublishedLawFromExactPairs) {
  std::vector<std::pair<double, double>> pairs;
  for (double ic = 1.9; ic <= 9.5 + 1e-9; ic += 0.76) pairs.emplace_back(ic, 61.315 * std::pow(ic, 0.153));
  const PowerLawFit f = fit_power_law(pairs);
  EXPECT_EQ(f.pairs, 11);
  EXPECT_NEAR(f.coefficient, 61.315, 1e-9);
  EXPECT_NEAR(f.exponent, 0.153, 1e-12);
  EXPECT_LT(f.coefficient_se, 1e-9);
  EXPECT_LT(f.exponent_se, 1e-12);
  EXPECT_LT(f.residual_rms_percent, 1e-9);
  EXPECT_NEAR(f.intensity_min, 1.9, 1e-12);
  EXPECT_NEAR(f.intensity_max, 9.5, 1e-9);
}

TEST(PowerLawFit, StandardErrorsGrowWithNoise) {
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<double> noise(40);
  for (double& z : noise) z = unit(rng);
  double last_a = 0.0, last_b = 0.0;
  for (double sigma : {0.005, 0.02, 0.08}) {  // relative noise on dRa
    std::vector<std::pair<double, double>> pairs;
    for (int i = 0; i < 40; ++i) {
      const double ic = 1.9 + (9.5 - 1.9) * i / 39.0;
      pairs.emplace_back(ic, 61.315 * std::pow(ic, 0.153) * std::exp(sigma * noise[i]));
    }
    const PowerLawFit f = fit_power_law(pairs);
    EXPECT_GT(f.coefficient_se, last_a) << sigma;
    EXPECT_GT(f.exponent_se, last_b) << sigma;
    EXPECT_NEAR(f.exponent, 0.153, 5 * f.exponent_se) << sigma;
    EXPECT_NEAR(f.coefficient, 61.315, 5 * f.coefficient_se) << sigma;
    last_a = f.coefficient_se;
    last_b = f.exponent_se;
  }
}

TEST(PowerLawFit, RefusesTooFewPairsAndNonPositiveValues) {
  const std::string two = error_of([] { fit_power_law({{2.0, 70.0}, {8.0, 85.0}}); });
  EXPECT_NE(two.find("2 pairs"), std::string::npos) << two;
  EXPECT_THROW(fit_power_law({{2.0, 70.0}, {0.0, 80.0}, {8.0, 85.0}}), std::invalid_argument);
  EXPECT_THROW(fit_power_law({{2.0, 70.0}, {4.0, -1.0}, {8.0, 85.0}}), std::invalid_argument);
  EXPECT_THROW(fit_power_law({{3.0, 70.0}, {3.0, 80.0}, {3.0, 85.0}}), std::invalid_argument);
}

TEST(PowerLawFit, ConfigSnippetLoadsAsThePredictorModel) {
  std::vector<std::pair<double, double>> pairs{{2.0, 70.0}, {4.0, 76.0}, {8.0, 85.0}, {12.0, 88.0}};
  const PowerLawFit f = fit_power_law(pairs);
  TempFile yaml("snippet.yaml", power_law_config_yaml(f, "pairs.csv"));
  const PredictorConfig c = load_predictor_config(yaml.path);
  EXPECT_NEAR(c.coefficient, f.coefficient, 1e-6 * f.coefficient);
  EXPECT_NEAR(c.exponent, f.exponent, 1e-6 * f.exponent);
  EXPECT_NEAR(c.fit_intensity_min, 2.0, 1e-9);
  EXPECT_NEAR(c.fit_intensity_max, 12.0, 1e-9);
  EXPECT_EQ(c.cell_size, PredictorConfig().cell_size);
}

TEST(PairsCsv, ReadsTheNamedColumnsAndNamesTheLineOfABadValue) {
  TempFile good("good.csv", "# measured\nrun,dRa_percent, intensity_W_m2\nA1,67,1.9\n\nA2,88,9.5\nA3,75.5,4\n");
  const PairsTable t = read_pairs_csv(good.path);
  ASSERT_EQ(t.pairs.size(), 3u);
  EXPECT_EQ(t.pairs[0], std::make_pair(1.9, 67.0));
  EXPECT_EQ(t.pairs[2], std::make_pair(4.0, 75.5));
  EXPECT_EQ(t.lines[1], 5);

  EXPECT_NE(error_of([] { read_pairs_csv("/nonexistent/pairs.csv"); }).find("cannot open"), std::string::npos);
  TempFile no_col("nocol.csv", "intensity_W_m2,dra\n1,2\n");
  EXPECT_NE(error_of([&] { read_pairs_csv(no_col.path); }).find("dRa_percent"), std::string::npos);
  TempFile bad("bad.csv", "intensity_W_m2,dRa_percent\n2,70\n3,7x\n");
  const std::string e = error_of([&] { read_pairs_csv(bad.path); });
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("7x"), std::string::npos) << e;
  TempFile neg("neg.csv", "intensity_W_m2,dRa_percent\n2,70\n-3,70\n");
  EXPECT_NE(error_of([&] { read_pairs_csv(neg.path); }).find(":3:"), std::string::npos);
  TempFile short_row("short.csv", "intensity_W_m2,dRa_percent\n2\n");
  EXPECT_NE(error_of([&] { read_pairs_csv(short_row.path); }).find(":2:"), std::string::npos);
}

TEST(PredictorConfig, TheShippedFileLoadsWithTheSpecValues) {
  const PredictorConfig c = load_predictor_config(kConfig);
  EXPECT_EQ(c.cell_size, 0.001);
  EXPECT_EQ(c.regions, std::vector<std::string>{"measured_face"});
  EXPECT_EQ(c.work, "loading");
  EXPECT_EQ(c.sliding_work_weight, 0.0);
  EXPECT_EQ(c.model, "power_law");
  EXPECT_EQ(c.coefficient, 61.315);
  EXPECT_EQ(c.exponent, 0.153);
  EXPECT_EQ(c.ra0_um, 17.9);
  EXPECT_EQ(c.fit_intensity_min, 1.9);
  EXPECT_EQ(c.fit_intensity_max, 9.5);
  EXPECT_EQ(c.profile_region, "measured_face");
  EXPECT_EQ(c.plane_tolerance, 0.005);
}

TEST(PredictorConfig, BadValuesAreRefusedNamingTheKey) {
  const auto refused = [](const std::string& body, const std::string& key) {
    TempFile f("bad.yaml", "predictor:\n" + body + "\n");
    const std::string e = error_of([&] { load_predictor_config(f.path); });
    EXPECT_NE(e.find("predictor." + key), std::string::npos) << body << " -> " << e;
    EXPECT_NE(e.find(f.path), std::string::npos) << e;
  };
  refused("  cell_size: 0", "cell_size");
  refused("  cell_size: 1", "cell_size");
  refused("  model: linear", "model");
  refused("  work: peak", "work");
  refused("  sliding_work_weight: -0.1", "sliding_work_weight");
  refused("  exponent: -0.153", "exponent");
  refused("  coefficient: abc", "coefficient");
  refused("  regions: []", "regions");
  refused("  regions: [measured_face, measured_face]", "regions");
  refused("  profile_region: channel", "profile_region");
  refused("  max_dra_percent: 120", "max_dra_percent");
  refused("  fit_intensity_min: 10", "fit_intensity_max");
  refused("  plane_tolerence: 0.005", "plane_tolerence");
  TempFile missing("missing.yaml", "other: 1\n");
  EXPECT_NE(error_of([&] { load_predictor_config(missing.path); }).find("predictor"), std::string::npos);
}
