// Loading config/materials.yaml (SPEC sections 2 and 4) and refusing bad material and
// settings files with messages that name the file and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/settings.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"

using namespace vf::dem;
namespace fs = std::filesystem;

namespace {

const std::string kMaterials = std::string(VF_SOURCE_DIR) + "/config/materials.yaml";
const std::string kDem = std::string(VF_SOURCE_DIR) + "/config/dem.yaml";

TEST(Materials, ConfigFileHasTheSpecValues) {
  const MaterialTable t = load_materials(kMaterials);
  const int c = t.id("ceramic"), s = t.id("steel"), pu = t.id("polyurethane");
  // SPEC 2.
  EXPECT_DOUBLE_EQ(t.material(c).density, 2520.0);
  EXPECT_DOUBLE_EQ(t.material(c).youngs_modulus, 77e9);
  EXPECT_DOUBLE_EQ(t.material(c).poisson_ratio, 0.19);
  EXPECT_DOUBLE_EQ(t.material(s).density, 5930.0);
  EXPECT_DOUBLE_EQ(t.material(s).youngs_modulus, 210e9);
  EXPECT_DOUBLE_EQ(t.material(pu).density, 1250.0);
  EXPECT_DOUBLE_EQ(t.material(pu).youngs_modulus, 0.1e9);
  EXPECT_DOUBLE_EQ(t.material(pu).poisson_ratio, 0.45);
  ASSERT_TRUE(t.has("sensor_steel"));
  EXPECT_DOUBLE_EQ(t.material(t.id("sensor_steel")).density, 3610.0);
  // SPEC 4, in both orders.
  for (auto [a, b] : {std::pair<int, int>{c, c}, {c, s}, {s, c}, {c, pu}, {pu, c}}) {
    const PairParams& p = t.pair(a, b);
    const double mu = (a == c && b == c) ? 0.41 : (a == pu || b == pu) ? 0.93 : 0.27;
    const double e = (a == c && b == c) ? 0.72 : (a == pu || b == pu) ? 0.76 : 0.95;
    EXPECT_DOUBLE_EQ(p.friction, mu) << t.material(a).name << "-" << t.material(b).name;
    EXPECT_DOUBLE_EQ(p.restitution, e) << t.material(a).name << "-" << t.material(b).name;
    EXPECT_NEAR(p.damping_ratio, damping_ratio_from_restitution(e), 1e-15);
    EXPECT_EQ(p.stiffness, 0.0);  // k_n from f_k E L, no override
  }
  EXPECT_DOUBLE_EQ(t.pair(c, t.id("sensor_steel")).friction, 0.27);
  EXPECT_DOUBLE_EQ(t.pair(c, t.id("sensor_steel")).restitution, 0.95);
  // Every pair is set.
  EXPECT_NO_THROW(t.require_complete(kMaterials));
}

// An experiment's `rolling_friction` (the diagnosis's rolling-resistance candidate) gives every pair
// the same mu_r and leaves the rest of each pair as the file has it.
TEST(Materials, OneRollingFrictionForEveryPair) {
  MaterialTable t = load_materials(kMaterials);
  EXPECT_FALSE(t.any_rolling_friction());
  const PairParams before = t.pair(t.id("ceramic"), t.id("polyurethane"));
  t.set_rolling_friction(0.05);
  EXPECT_TRUE(t.any_rolling_friction());
  for (int a = 0; a < t.size(); ++a)
    for (int b = 0; b < t.size(); ++b) EXPECT_EQ(t.pair(a, b).rolling_friction, 0.05) << a << " " << b;
  const PairParams after = t.pair(t.id("ceramic"), t.id("polyurethane"));
  EXPECT_EQ(after.friction, before.friction);
  EXPECT_EQ(after.restitution, before.restitution);
  EXPECT_EQ(after.damping_ratio, before.damping_ratio);
  EXPECT_THROW(t.set_rolling_friction(1.5), ConfigError);
  EXPECT_THROW(t.set_rolling_friction(-0.01), ConfigError);
}

TEST(Materials, UnknownNameIsRefusedNamingIt) {
  const MaterialTable t = load_materials(kMaterials);
  try {
    t.id("granite");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("granite"), std::string::npos) << e.what();
  }
}

class BadFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vf_test_materials_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  // A valid two-material file with one line replaced.
  static std::string materials(const std::string& ceramic_density = "2520", const std::string& cc = "",
                               const std::string& cp = "") {
    return "materials:\n"
           "  ceramic: {density: " + ceramic_density + ", youngs_modulus: 77.0e9, poisson_ratio: 0.19}\n"
           "  polyurethane: {density: 1250, youngs_modulus: 0.1e9, poisson_ratio: 0.45}\n"
           "pairs:\n" +
           (cc.empty() ? "  - {materials: [ceramic, ceramic], friction: 0.41, restitution: 0.72}\n" : cc) +
           (cp.empty() ? "  - {materials: [ceramic, polyurethane], friction: 0.93, restitution: 0.76}\n" : cp) +
           "  - {materials: [polyurethane, polyurethane], friction: 0.9, restitution: 0.7}\n";
  }

  // Loading must fail with a ConfigError naming the file and every one of `words`.
  void expect_refused(const std::string& file, std::initializer_list<const char*> words) {
    try {
      load_materials(file);
      ADD_FAILURE() << file << " was accepted";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file), std::string::npos) << "message does not name the file: " << msg;
      for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << "message lacks '" << w << "': " << msg;
    }
  }

  void expect_settings_refused(const std::string& file, std::initializer_list<const char*> words) {
    try {
      load_settings(file);
      ADD_FAILURE() << file << " was accepted";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file), std::string::npos) << "message does not name the file: " << msg;
      for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << "message lacks '" << w << "': " << msg;
    }
  }

  fs::path dir_;
};

TEST_F(BadFiles, ValidBaseFileLoads) {
  const MaterialTable t = load_materials(write("good.yaml", materials()));
  EXPECT_EQ(t.size(), 2);
  EXPECT_DOUBLE_EQ(t.pair(t.id("polyurethane"), t.id("ceramic")).friction, 0.93);
}

TEST_F(BadFiles, MissingPairIsRefused) {
  std::string text = materials();
  const std::string line = "  - {materials: [ceramic, polyurethane], friction: 0.93, restitution: 0.76}\n";
  text.erase(text.find(line), line.size());
  expect_refused(write("missing_pair.yaml", text), {"pairs", "ceramic", "polyurethane"});
}

TEST_F(BadFiles, RestitutionZeroIsRefused) {
  expect_refused(write("e0.yaml", materials("2520", "  - {materials: [ceramic, ceramic], friction: 0.41, restitution: 0}\n")),
                 {"restitution"});
}

TEST_F(BadFiles, RestitutionAboveOneIsRefused) {
  expect_refused(write("e12.yaml", materials("2520", "", "  - {materials: [ceramic, polyurethane], friction: 0.9, restitution: 1.2}\n")),
                 {"restitution", "1.2"});
}

TEST_F(BadFiles, NegativeFrictionIsRefused) {
  expect_refused(write("mu.yaml", materials("2520", "  - {materials: [ceramic, ceramic], friction: -0.1, restitution: 0.72}\n")),
                 {"friction"});
}

TEST_F(BadFiles, RollingFrictionOutsideZeroToOneIsRefused) {
  const auto ceramic_pair = [](const char* mu_r) {
    return std::string("  - {materials: [ceramic, ceramic], friction: 0.41, restitution: 0.72, rolling_friction: ") + mu_r +
           "}\n";
  };
  expect_refused(write("mu_r.yaml", materials("2520", ceramic_pair("-0.01"))), {"rolling_friction"});
  expect_refused(write("mu_r1.yaml", materials("2520", ceramic_pair("1.5"))), {"rolling_friction", "1.5"});
}

TEST_F(BadFiles, NonPositiveDensityIsRefused) {
  expect_refused(write("rho0.yaml", materials("0")), {"ceramic", "density"});
  expect_refused(write("rho_neg.yaml", materials("-2520")), {"ceramic", "density"});
}

TEST_F(BadFiles, UnknownMaterialInPairIsRefused) {
  expect_refused(write("unknown.yaml", materials("2520", "  - {materials: [ceramic, granite], friction: 0.41, restitution: 0.72}\n")),
                 {"materials", "granite"});
  // Not a name at all, and not two of them.
  expect_refused(write("not_a_name.yaml", materials("2520", "  - {materials: [ceramic, {a: 1}], friction: 0.41, restitution: 0.72}\n")),
                 {"materials"});
  expect_refused(write("one_name.yaml", materials("2520", "  - {materials: [ceramic], friction: 0.41, restitution: 0.72}\n")),
                 {"materials"});
}

TEST_F(BadFiles, MissingKeysAndBrokenYamlAreRefused) {
  expect_refused(write("no_e.yaml", materials("2520", "  - {materials: [ceramic, ceramic], friction: 0.41}\n")),
                 {"restitution"});
  expect_refused(write("typo.yaml", materials("2520", "  - {materials: [ceramic, ceramic], friction: 0.41, restitution: 0.72, restitusion: 0.7}\n")),
                 {"restitusion"});
  expect_refused(write("broken.yaml", "materials: {ceramic: [1, 2\n"), {});
  expect_refused((dir_ / "absent.yaml").string(), {});
}

TEST_F(BadFiles, SettingsFileLoadsAndRefusesBadKeys) {
  // The shipped dem.yaml loads and holds the documented defaults.
  const Settings d = load_settings(kDem);
  EXPECT_DOUBLE_EQ(d.stiffness_factor, 1e-3);
  EXPECT_DOUBLE_EQ(d.timestep, 0.0);
  EXPECT_DOUBLE_EQ(d.gravity.z(), -9.81);
  EXPECT_FALSE(d.sphere_orientation);

  const Settings s = load_settings(write("dem_ok.yaml", "stiffness_factor: 2.0e-3\ntimestep_fraction: 0.5\nthreads: 2\n"));
  EXPECT_DOUBLE_EQ(s.stiffness_factor, 2e-3);
  EXPECT_DOUBLE_EQ(s.timestep_fraction, 0.5);
  EXPECT_EQ(s.threads, 2);
  EXPECT_DOUBLE_EQ(s.skin, Settings().skin);  // missing keys keep the defaults

  expect_settings_refused(write("dem_unknown.yaml", "stiffness_factor: 1.0e-3\nstifness_factor: 1.0e-3\n"),
                          {"stifness_factor"});
  expect_settings_refused(write("dem_range.yaml", "timestep_fraction: 2.0\n"), {"timestep_fraction", "2"});
  expect_settings_refused(write("dem_negative.yaml", "stiffness_factor: -1\n"), {"stiffness_factor"});
  expect_settings_refused(write("dem_type.yaml", "max_speed: fast\n"), {"max_speed"});
  EXPECT_TRUE(load_settings(write("dem_turn.yaml", "sphere_orientation: true\n")).sphere_orientation);
  expect_settings_refused(write("dem_flag.yaml", "sphere_orientation: 2\n"), {"sphere_orientation"});
}

TEST_F(BadFiles, ProcessFluidIsOffByDefaultAndBadValuesAreRefused) {
  EXPECT_FALSE(load_settings(kDem).fluid.present());  // the study's DEM leaves the fluid out
  const Settings wet = load_settings(write("dem_fluid.yaml", "fluid: {density: 1000, level: 0.05}\n"));
  EXPECT_TRUE(wet.fluid.present());
  EXPECT_DOUBLE_EQ(wet.fluid.level, 0.05);
  EXPECT_DOUBLE_EQ(wet.fluid.viscosity, 1e-3);
  expect_settings_refused(write("dem_fluid_density.yaml", "fluid: {density: -1000}\n"), {"fluid.density"});
  expect_settings_refused(write("dem_fluid_viscosity.yaml", "fluid: {density: 1000, viscosity: 0}\n"),
                          {"fluid.viscosity"});
  expect_settings_refused(write("dem_fluid_key.yaml", "fluid: {density: 1000, hight: 0.1}\n"), {"hight"});
  expect_settings_refused(write("dem_fluid_wet.yaml", "fluid: {density: 1000, wet_friction: 1.5}\n"),
                          {"fluid.wet_friction"});
}

}  // namespace

// "--set machine.fill_cache=" must mean "no cache", not a folder called "null".
TEST(YamlReader, AKeyWithoutAValueIsAnEmptyText) {
  const fs::path file = fs::temp_directory_path() / ("vf_yaml_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "machine:\n  fill_cache: ../results/fills\n  name:\n";
  const YamlReader root = YamlReader::open(file.string(), {"machine.fill_cache="});
  EXPECT_EQ(root.child("machine").text("fill_cache"), "");
  EXPECT_EQ(root.child("machine").text("name", "fallback"), "");
  EXPECT_EQ(YamlReader::open(file.string()).child("machine").text("fill_cache"), "../results/fills");
  fs::remove(file);
}

// "--set dem_overrides={fluid: ...}" must keep the experiment's max_overlap_fraction, which the
// overlap guard needs; a list given for a list still replaces it.
TEST(YamlReader, AMapOverrideSetsItsKeysAndKeepsTheOthers) {
  const fs::path file = fs::temp_directory_path() / ("vf_yaml_merge_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "dem_overrides:\n  max_overlap_fraction: 0.5\n  fluid: {density: 0, viscosity: 0.001}\n"
                         "machine:\n  workpieces: [{type: A}, {type: B}]\n";
  const YamlReader root = YamlReader::open(
      file.string(), {"dem_overrides={fluid: {density: 1000, level: 0.03}}", "machine.workpieces=[{type: sensor}]",
                      "machine.workpieces.0={seed: 3}"});
  const YamlReader dem = root.child("dem_overrides");
  EXPECT_EQ(dem.number("max_overlap_fraction"), 0.5);
  EXPECT_EQ(dem.child("fluid").number("density"), 1000.0);
  EXPECT_EQ(dem.child("fluid").number("level"), 0.03);
  EXPECT_EQ(dem.child("fluid").number("viscosity"), 0.001);
  const YamlReader workpieces = root.child("machine").child("workpieces");
  ASSERT_EQ(workpieces.size(), 1u);
  EXPECT_EQ(workpieces.item(0).text("type"), "sensor");
  EXPECT_EQ(workpieces.item(0).number("seed"), 3.0);
  fs::remove(file);
}
