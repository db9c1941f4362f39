// A machine run end to end on a reduced fill: the fill has the right mass and no deep
// media-media overlaps, it is saved and reused, and a workpiece dropped into the running
// machine reaches the bulk and is hit by media on its measured face.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "virtual_finishing/experiments/experiment.hpp"

namespace fs = std::filesystem;
using vf::experiments::ExperimentResult;

namespace {

const std::string kRoot = VF_SOURCE_DIR;

std::map<std::string, double> figures(const ExperimentResult& r) {
  return {r.figures.begin(), r.figures.end()};
}

std::string write_config(const fs::path& dir) {
  const fs::path file = dir / "machine_small.yaml";
  std::ofstream(file) << "experiment: machine\n"
                      << "materials: " << kRoot << "/config/materials.yaml\n"
                      << "dem: " << kRoot << "/config/dem.yaml\n"
                      << "machine:\n"
                      << "  machine: " << kRoot << "/config/machine.yaml\n"
                      << "  meshes_dir: " << kRoot << "/meshes\n"
                      << "  media_file: " << kRoot << "/config/media.yaml\n"
                      << "  media: RS 11 G\n  media_mass: 2.0\n  disc_speed_rpm: 140\n"
                      << "  workpieces_file: " << kRoot << "/config/workpieces.yaml\n"
                      << "  workpieces: [{type: A, position: [0.10, 0.0, 0.05], collision_radius: 0.001}]\n"
                      << "  settle_time: 0.3\n  spin_up_time: 0.2\n  duration: 0.3\n"
                      << "  fill_cache: " << (dir / "fills").string() << "\n";
  return file.string();
}

}  // namespace

TEST(MachineRun, FillIsSavedReusedAndTheWorkpieceIsHitInTheBulk) {
  const fs::path dir = fs::temp_directory_path() / ("vf_machine_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cfg = write_config(dir);

  const auto first = figures(vf::experiments::run_experiment(cfg, (dir / "a").string()));
  const double body_mass = 2520.0 * M_PI / 6.0 * 1e-6;  // one 10 mm sphere (kg)
  EXPECT_EQ(first.at("fill_reused"), 0.0);
  EXPECT_NEAR(first.at("fill_mass_kg"), 2.0, 0.5 * body_mass);
  EXPECT_EQ(first.at("media_bodies"), std::round(2.0 / body_mass));
  EXPECT_LT(first.at("largest_media_overlap_fraction"), 0.01);  // no overlap above 1 % of the size
  ASSERT_EQ(std::distance(fs::directory_iterator(dir / "fills"), fs::directory_iterator()), 1);

  const int wp = static_cast<int>(first.at("media_bodies"));  // the workpiece comes after the media
  const std::string face = "contacts_" + std::to_string(wp) + "_measured_face";
  ASSERT_TRUE(first.count(face)) << "no media contact on the measured face";
  EXPECT_GT(first.at(face), 5.0);
  // Dropped 50 mm above the disc onto a bed of two layers, it sinks into the bed.
  EXPECT_LT(first.at("final_height_m_" + std::to_string(wp)), 0.035);

  const auto second = figures(vf::experiments::run_experiment(cfg, (dir / "b").string()));
  EXPECT_EQ(second.at("fill_reused"), 1.0);
  EXPECT_EQ(second.at("media_bodies"), first.at("media_bodies"));
  fs::remove_all(dir);
}
