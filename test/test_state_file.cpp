// Saved body states: exact round trip, and refusal of files that belong elsewhere or are broken;
// the space-filling order in which a fill is added back.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/space_filling_order.hpp"
#include "virtual_finishing/dem/state_file.hpp"

using namespace vf::dem;

namespace {

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vf_state_" + std::to_string(::getpid()) + "_" + name)).string();
}

// Their quaternions are unit only to round-off, as an integrated body's are.
std::vector<BodyState> sample_states() {
  std::vector<BodyState> s;
  for (int i = 0; i < 5; ++i) {
    Quat q(Eigen::AngleAxisd(0.3 * i + 0.1, Vec3(1, 2, 3).normalized()));
    q.coeffs() *= 1.0 + 3e-13 * i;
    s.push_back({Vec3(0.1 * i, 1.0 / 3.0, -2e-7 * i), q, Vec3(1e-3 * i, M_PI, 0.0), Vec3(0.0, -i / 7.0, 1e10)});
  }
  return s;
}

}  // namespace

TEST(StateFile, RoundTripIsExact) {
  const std::string f = temp_file("roundtrip");
  const auto states = sample_states();
  save_states(f, "RS 11 G x5 in bowl_wall+disc", 1.25, states);
  const auto back = load_states(f, "RS 11 G x5 in bowl_wall+disc");
  ASSERT_EQ(back.size(), states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(back[i].position, states[i].position);
    EXPECT_EQ(back[i].velocity, states[i].velocity);
    EXPECT_EQ(back[i].angular_velocity, states[i].angular_velocity);
    // Every bit: the run that pours a fill goes on from these states, and every run that
    // reuses the fill from the file's.
    EXPECT_EQ(back[i].orientation.coeffs(), states[i].orientation.coeffs());
  }
  std::filesystem::remove(f);
}

TEST(StateFile, AFillOfOtherMediaIsRefused) {
  const std::string f = temp_file("otherkey");
  save_states(f, "RS 11 G x5", 0.0, sample_states());
  try {
    load_states(f, "RS 10/15 S x5");
    FAIL() << "a fill of other media was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("RS 11 G x5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
  std::filesystem::remove(f);
}

TEST(StateFile, TruncatedOrCorruptFilesAreRefused) {
  const std::string f = temp_file("broken");
  save_states(f, "k", 0.0, sample_states());
  std::ifstream in(f);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto refused_with = [&](const std::string& broken, const std::string& why) {
    std::ofstream(f) << broken;
    try {
      load_states(f, "k");
      ADD_FAILURE() << "accepted a file that should fail with '" << why << "'";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  // Four header lines, then one line per body: the last two lines dropped, the last one cut short,
  // and a number of the first body overwritten.
  const std::size_t third_body_ends = text.rfind('\n', text.rfind('\n', text.size() - 2) - 1) + 1;
  refused_with(text.substr(0, third_body_ends), "truncated, 3 of 5 bodies");
  refused_with(text.substr(0, text.size() - 40), "line 9 is corrupt");
  std::string corrupt = text;
  corrupt.replace(corrupt.find("bodies: 5\n") + 12, 3, "x#!");
  refused_with(corrupt, "line 5 is corrupt");
  // The first body's orientation twice a unit quaternion.
  std::vector<BodyState> doubled = sample_states();
  doubled[0].orientation.coeffs() *= 2.0;
  save_states(f, "k", 0.0, doubled);
  std::ifstream saved(f);
  refused_with(std::string((std::istreambuf_iterator<char>(saved)), {}),
               "line 5 is corrupt (its orientation is not a unit quaternion)");
  EXPECT_THROW(load_states(f + ".missing", "k"), ConfigError);
  std::filesystem::remove(f);
}

// A fill is added along a space-filling curve: the order is a permutation, deterministic, and
// puts neighbours in space near each other in the order (unlike the shuffled input).
TEST(SpaceFillingOrder, NeighboursInSpaceComeNearInOrder) {
  std::vector<Vec3> lattice;
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) lattice.push_back(0.01 * Vec3(x, y, z));
  std::mt19937 rng(3);
  std::shuffle(lattice.begin(), lattice.end(), rng);
  const std::vector<int> order = space_filling_order(lattice, 0.01);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < static_cast<int>(sorted.size()); ++i) ASSERT_EQ(sorted[i], i);
  EXPECT_EQ(order, space_filling_order(lattice, 0.01));
  auto mean_step = [&](const std::vector<int>& idx) {
    double sum = 0.0;
    for (std::size_t k = 1; k < idx.size(); ++k) sum += (lattice[idx[k]] - lattice[idx[k - 1]]).norm();
    return sum / (idx.size() - 1);
  };
  std::vector<int> input(lattice.size());
  std::iota(input.begin(), input.end(), 0);
  EXPECT_LT(mean_step(order), 0.02);          // mostly one lattice step of 0.01 m
  EXPECT_GT(mean_step(input), 0.05);          // the shuffled input jumps across the block
}
