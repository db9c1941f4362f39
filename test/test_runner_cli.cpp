// The offline runner as a user meets it: a short bowl experiment writes a real bag that rosbag
// reads back, bad inputs are refused with messages that name the file and key, and the
// committed meshes are what scripts/make_meshes.py generates; Ctrl-C keeps what a machine run recorded.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "virtual_finishing/MediaState.h"
#include "../src/nodes/sim_recorder.hpp"
#include "machine_test_config.hpp"

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct RunResult {
  int status;
  std::string output;
};

RunResult run(const std::string& args) {
  const std::string cmd = std::string(VF_RUN) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

std::string source(const std::string& rel) { return std::string(VF_SOURCE_DIR) + "/" + rel; }

// Runs vf_run with `args` and presses Ctrl-C (SIGINT) once its output holds `cue`; kills it
// after `deadline_s` (and if this test dies first).
struct InterruptedRun {
  int status;           // exit status, -1 when it did not exit
  std::string output;
  bool interrupted;     // the cue came and SIGINT was sent
};
InterruptedRun run_and_interrupt(std::vector<std::string> args, const std::string& cue, double deadline_s) {
  args.insert(args.begin(), VF_RUN);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out[2];
  if (pipe(out) != 0) return {-1, "pipe failed", false};
  const pid_t pid = fork();
  if (pid < 0) return {-1, "fork failed", false};
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    dup2(out[1], 1);
    dup2(out[1], 2);
    close(out[0]);
    close(out[1]);
    execv(VF_RUN, argv.data());
    _exit(127);
  }
  close(out[1]);
  InterruptedRun r{-1, "", false};
  std::array<char, 4096> buf{};
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(deadline_s);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    pollfd p{out[0], POLLIN, 0};
    if (left.count() <= 0 || poll(&p, 1, static_cast<int>(left.count())) <= 0) {
      kill(pid, SIGKILL);
      r.output += "\n[killed after " + std::to_string(deadline_s) + " s]";
      break;
    }
    const ssize_t n = read(out[0], buf.data(), buf.size());
    if (n <= 0) break;
    r.output.append(buf.data(), n);
    if (!r.interrupted && r.output.find(cue) != std::string::npos) r.interrupted = kill(pid, SIGINT) == 0;
  }
  close(out[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.status = WEXITSTATUS(status);
  return r;
}

// A bowl experiment of `count` spheres over `duration` s, written next to the real configs so
// that its relative paths resolve the same way.
std::string write_bowl_config(const fs::path& dir, int count, double duration, const std::string& extra = "") {
  const fs::path file = dir / "bowl.yaml";
  std::ofstream(file) << "experiment: bowl_fill\n"
                      << "materials: " << source("config/materials.yaml") << "\n"
                      << "dem: " << source("config/dem.yaml") << "\n"
                      << "output_period: 0.01\n" << extra
                      << "bowl_fill:\n"
                      << "  walls:\n"
                      << "    - {mesh: " << source("meshes/bowl_wall.stl") << ", material: polyurethane}\n"
                      << "    - {mesh: " << source("meshes/disc.stl")
                      << ", material: polyurethane, motion: {type: rotation, speed_rpm: 140}}\n"
                      << "  media_material: ceramic\n  media_diameter: 0.010\n  count: " << count << "\n"
                      << "  fill: {radius: 0.1, z_min: 0.03, spacing: 0.014}\n"
                      << "  duration: " << duration << "\n";
  return file.string();
}

class RunnerCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vf_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(RunnerCli, BowlExperimentWritesABagThatRosbagReads) {
  const RunResult r = run(write_bowl_config(dir_, 40, 0.1) + " --out " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("results in"), std::string::npos) << r.output;

  rosbag::Bag bag((dir_ / "out" / "session.bag").string(), rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery("/dem/media"));
  int frames = 0;
  double last_stamp = -1.0, lowest = 1e9;
  for (const rosbag::MessageInstance& m : view) {
    const auto poses = m.instantiate<virtual_finishing::MediaState>();
    ASSERT_TRUE(poses);
    EXPECT_EQ(poses->header.frame_id, "world");
    EXPECT_EQ(poses->poses.size(), 40u);
    EXPECT_EQ(poses->type.size(), 40u);
    EXPECT_GT(poses->header.stamp.toSec(), last_stamp);
    last_stamp = poses->header.stamp.toSec();
    for (const auto& p : poses->poses) lowest = std::min(lowest, p.position.z);
    ++frames;
  }
  EXPECT_EQ(frames, 6);                // media_period 0.02 s of config/session.yaml: 0 .. 0.1 s
  EXPECT_NEAR(last_stamp, 0.1, 0.002);
  EXPECT_GT(lowest, -0.005);           // nobody fell through the disc
  EXPECT_TRUE(fs::exists(dir_ / "out" / "timeseries.csv"));
}

TEST_F(RunnerCli, SameConfigAndSeedGiveTheSameResult) {
  const std::string cfg = write_bowl_config(dir_, 30, 0.05);
  ASSERT_EQ(run(cfg + " --no-bag --out " + (dir_ / "a").string()).status, 0);
  ASSERT_EQ(run(cfg + " --no-bag --out " + (dir_ / "b").string()).status, 0);
  auto slurp = [](const fs::path& f) { std::ifstream in(f); return std::string(std::istreambuf_iterator<char>(in), {}); };
  const std::string a = slurp(dir_ / "a" / "final_state.csv");
  EXPECT_GT(a.size(), 100u);
  EXPECT_EQ(a, slurp(dir_ / "b" / "final_state.csv"));
}

TEST_F(RunnerCli, OutOfRangeKeyIsRefusedWithItsName) {
  const RunResult r = run(write_bowl_config(dir_, 10, 0.01, "dem_overrides: {stiffness_factor: -1}\n") + " --no-bag --out " +
                    (dir_ / "o").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("dem_overrides.stiffness_factor"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bowl.yaml"), std::string::npos) << r.output;
}

TEST_F(RunnerCli, TimestepAboveTheLimitIsRefusedWithTheLimit) {
  const RunResult r = run(write_bowl_config(dir_, 10, 0.01, "dem_overrides: {timestep: 1.0e-3}\n") + " --no-bag --out " +
                    (dir_ / "o").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("dem.timestep"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stability limit 1.3"), std::string::npos) << r.output;
}

TEST_F(RunnerCli, BrokenStlIsRefusedNamingTheFile) {
  std::string cfg = write_bowl_config(dir_, 10, 0.01);
  const fs::path broken = dir_ / "broken.stl";
  std::ofstream(broken) << "solid broken\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0\n";
  std::ifstream in(cfg);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find(source("meshes/disc.stl")), source("meshes/disc.stl").size(), broken.string());
  std::ofstream(cfg) << text;
  const RunResult r = run(cfg + " --no-bag --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("broken.stl"), std::string::npos) << r.output;
}

TEST_F(RunnerCli, UnknownExperimentTypeIsRefused) {
  const fs::path cfg = dir_ / "x.yaml";
  std::ofstream(cfg) << "experiment: tumble\nmaterials: " << source("config/materials.yaml") << "\n";
  const RunResult r = run(cfg.string() + " --no-bag --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("'tumble' is not an experiment"), std::string::npos) << r.output;
}

// Ctrl-C on a long machine run: the run ends at its next frame, and the bag it recorded, the
// summary of the time it ran and the exit status 130 say so (it used to end with the bag alone).
TEST_F(RunnerCli, CtrlCOnAMachineRunKeepsTheBagAndWritesTheSummary) {
  const fs::path cfg = dir_ / "machine.yaml";
  std::ofstream(cfg) << machine_config_head() << "  media: RS 11 G\n  media_mass: 1.0\n  settle_time: 0.1\n"
                     << "  spin_up_time: 0.1\n  duration: 5\n  progress_period: 0.05\n";
  const InterruptedRun r =
      run_and_interrupt({cfg.string(), "--out", (dir_ / "out").string()}, "per simulated second", 120.0);
  ASSERT_TRUE(r.interrupted) << r.output;
  EXPECT_EQ(r.status, 130) << r.output;
  std::ifstream in(dir_ / "out" / "summary.txt");
  const std::string summary((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(summary.find("stopped on request"), std::string::npos) << summary;
  EXPECT_NE(summary.find("simulated_seconds_since_disc_start"), std::string::npos) << summary;
  rosbag::Bag bag((dir_ / "out" / "session.bag").string(), rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery("/dem/media"));
  EXPECT_GT(view.size(), 5u);  // the pour's frames and the turning phase's first
}

// A machine run that becomes unstable once the disc turns (here: a speed limit below the speeds
// the disc throws the media at) ends with the error and exit status 3, and keeps what it recorded:
// the bag closed, and the summary of the time it ran saying where and why it stopped.
TEST_F(RunnerCli, AnUnstableMachineRunKeepsTheBagAndWritesTheSummary) {
  const fs::path cfg = dir_ / "machine.yaml";
  std::ofstream(cfg) << machine_config_head() << "  media: RS 11 G\n  media_mass: 1.0\n  settle_time: 0.1\n"
                     << "  spin_up_time: 0.1\n  duration: 5\n";
  const RunResult r =
      run(cfg.string() + " --out " + (dir_ / "out").string() + " --set 'dem_overrides={max_speed: 2}'");
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("error: unstable run at t = "), std::string::npos) << r.output;
  std::ifstream in(dir_ / "out" / "summary.txt");
  const std::string summary((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(summary.find("stopped unstable at t = "), std::string::npos) << summary;
  EXPECT_NE(summary.find("(limit dem.max_speed = 2 m/s)"), std::string::npos) << summary;
  EXPECT_NE(summary.find("simulated_seconds_since_disc_start"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "region_contacts.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "flow_profile.csv"));
  rosbag::Bag bag((dir_ / "out" / "session.bag").string(), rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery("/dem/media"));
  EXPECT_GT(view.size(), 5u);  // the pour's frames and the turning phase's first
}

// The recorders' side of a stop (SimRecorder::stop_requested), which the Ctrl-C test above meets
// only when the signal lands inside a frame: a run that has not asked (a pour) must be thrown out
// by write, one that asks (a machine run once its fill is made) must not, and ends itself.
struct NoOut {
  template <class M>
  void put(const std::string&, const M&, const ros::Time&, bool) {}
};
class WantsStop : public vf::nodes::SimRecorder<NoOut> {
 public:
  using SimRecorder::SimRecorder;
  bool wanted = false;

 protected:
  bool stop_wanted() const override { return wanted; }
};

TEST(RecorderStop, ARunThatAsksEndsItselfAndIsNeverThrownOut) {
  NoOut out;
  WantsStop pour(out, vf::nodes::RecorderPeriods{});
  EXPECT_FALSE(pour.must_throw());
  pour.wanted = true;                    // Ctrl-C while pouring: nobody asks
  EXPECT_TRUE(pour.must_throw());
  EXPECT_FALSE(pour.stopped());

  WantsStop machine(out, vf::nodes::RecorderPeriods{});
  EXPECT_FALSE(machine.stop_requested()); // asked once the fill is made: nothing yet
  machine.wanted = true;                  // Ctrl-C during a frame
  EXPECT_FALSE(machine.must_throw());     // write returns, and the run ends itself after it
  EXPECT_TRUE(machine.stop_requested());
  EXPECT_TRUE(machine.stopped());
  machine.wanted = false;
  EXPECT_TRUE(machine.stop_requested());  // a stop once given stays given
}

TEST(CommittedMeshes, AreWhatTheGeneratorMakesAndFaceTheMedia) {
  const std::string cmd = "bash " + source("test/test_meshes_regenerate.sh") + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}
