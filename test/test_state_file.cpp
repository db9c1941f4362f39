// Saved body states: exact round trip, and refusal of files that belong elsewhere or are broken.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/state_file.hpp"

using namespace vf::dem;

namespace {

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vf_state_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::vector<BodyState> sample_states() {
  std::vector<BodyState> s;
  for (int i = 0; i < 5; ++i)
    s.push_back({Vec3(0.1 * i, 1.0 / 3.0, -2e-7 * i), Quat(Eigen::AngleAxisd(0.3 * i + 0.1, Vec3(1, 2, 3).normalized())),
                 Vec3(1e-3 * i, M_PI, 0.0), Vec3(0.0, -i / 7.0, 1e10)});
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
    EXPECT_NEAR(back[i].orientation.angularDistance(states[i].orientation), 0.0, 1e-15);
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
  std::string text((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(f) << text.substr(0, text.size() - 40);  // cut into the last line and drop the rest
  EXPECT_THROW(load_states(f, "k"), ConfigError);
  std::string corrupt = text;
  corrupt.replace(corrupt.find("bodies: 5\n") + 12, 3, "x#!");
  std::ofstream(f) << corrupt;
  EXPECT_THROW(load_states(f, "k"), ConfigError);
  EXPECT_THROW(load_states(f + ".missing", "k"), ConfigError);
  std::filesystem::remove(f);
}
