// The calibration experiments of SPEC section 6 recover the configured contact parameters.
#include <gtest/gtest.h>

#include <cmath>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/experiments/experiment.hpp"

using vf::experiments::ExperimentResult;
using vf::experiments::run_experiment;

namespace {

std::string experiment_config(const std::string& name) {
  return std::string(VF_SOURCE_DIR) + "/config/experiments/" + name + ".yaml";
}

void expect_within(const ExperimentResult& r, double tolerance, int expected_count) {
  ASSERT_EQ(static_cast<int>(r.measurements.size()), expected_count);
  for (const auto& m : r.measurements)
    EXPECT_LT(std::abs(m.relative_error()), tolerance)
        << m.label << ": " << m.quantity << " configured " << m.configured << ", measured " << m.measured;
}

}  // namespace

TEST(Calibration, DropTestRecoversRestitutionOnSteelAndPolyurethane) {
  const ExperimentResult r = run_experiment(experiment_config("drop_test"), "");
  expect_within(r, 0.02, 6);  // 2 plates x 3 heights
}

TEST(Calibration, PendulumRecoversRestitutionForAllPairs) {
  const ExperimentResult r = run_experiment(experiment_config("pendulum"), "");
  expect_within(r, 0.03, 3);
}

TEST(Calibration, InclineRecoversFrictionIndependentOfLoad) {
  const ExperimentResult r = run_experiment(experiment_config("incline"), "");
  expect_within(r, 0.03, 6);  // 3 counterparts x 2 loads
  // The load has no effect: the two loads of each counterpart agree within 1 %.
  for (std::size_t i = 0; i + 1 < r.measurements.size(); i += 2)
    EXPECT_NEAR(r.measurements[i].measured, r.measurements[i + 1].measured, 0.01 * r.measurements[i].configured)
        << r.measurements[i].label << " vs " << r.measurements[i + 1].label;
}

// An experiment's one rolling friction for every pair is checked before anything runs.
TEST(Calibration, AnExperimentsRollingFrictionOutOfRangeIsRefusedByName) {
  try {
    run_experiment(experiment_config("drop_test"), "", nullptr, nullptr, {"rolling_friction=1.5"});
    FAIL() << "rolling_friction = 1.5 was accepted";
  } catch (const vf::dem::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rolling_friction"), std::string::npos) << e.what();
  }
}
