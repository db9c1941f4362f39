// A machine run end to end on a reduced fill: the fill has the right mass, no deep media-media
// overlaps and is at rest; it is saved and reused (the run that pours it and the runs that reuse
// it give the same result), and a workpiece dropped into the running machine reaches the bulk
// and is hit by media; a run stopped by its user reports what it ran, and a pause is not counted
// as computation.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "virtual_finishing/dem/media_config.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"
#include "virtual_finishing/experiments/experiment.hpp"
#include "virtual_finishing/experiments/machine_setup.hpp"

#include "machine_test_config.hpp"

namespace fs = std::filesystem;
using vf::experiments::ExperimentResult;

namespace {

const std::string kRoot = VF_SOURCE_DIR;

std::string file_text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The body samples in a run's flow_profile.csv (its last column, summed over the bins).
long profile_samples(const fs::path& out) {
  std::ifstream profile(out / "flow_profile.csv");
  std::string row;
  std::getline(profile, row);
  long samples = 0;
  while (std::getline(profile, row)) samples += std::stol(row.substr(row.rfind(',') + 1));
  return samples;
}

std::map<std::string, double> figures(const ExperimentResult& r) {
  return {r.figures.begin(), r.figures.end()};
}

std::string write_config(const fs::path& dir, const std::string& name = "machine_small.yaml",
                         const std::string& fill = "  media: RS 11 G\n  media_mass: 2.0\n",
                         const std::string& run = "  settle_time: 0.3\n  spin_up_time: 0.2\n  duration: 0.3\n"
                                                  "  workpieces: [{type: A, position: [0.10, 0.0, 0.05], "
                                                  "collision_radius: 0.001}]\n") {
  const fs::path file = dir / name;
  std::ofstream(file) << machine_config_head() << fill << run << "  fill_cache: " << (dir / "fills").string() << "\n";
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
  EXPECT_NEAR(first.at("fill_mass_kg"), 2.0, 0.5 * body_mass);  // every body inside the bowl
  EXPECT_EQ(first.at("media_bodies"), std::round(2.0 / body_mass));
  EXPECT_LT(first.at("largest_media_overlap_fraction"), 0.01);  // no overlap above 1 % of the size
  // Since the disc started: the media it throws, and the workpiece's fall, press some deeper.
  EXPECT_GT(first.at("largest_overlap_fraction_since_disc_start"), 0.01);
  EXPECT_LT(first.at("largest_overlap_fraction_since_disc_start"), 0.5);
  // At rest when the disc starts: the media fell into the bowl at about 1 m/s, and 0.3 s of settling
  // leaves them moving at a mean of under 1 cm/s.
  EXPECT_LT(first.at("settled_mean_media_speed_m_s"), 0.01);
  ASSERT_EQ(std::distance(fs::directory_iterator(dir / "fills"), fs::directory_iterator()), 1);

  const int wp = static_cast<int>(first.at("media_bodies"));  // the workpiece comes after the media
  // Media hit it, on whichever of its regions faces the flow in this short run.
  const std::string hits = "contacts_" + std::to_string(wp) + "_";
  double contacts = 0.0;
  for (const auto& [key, value] : first)
    if (key.rfind(hits, 0) == 0) contacts += value;
  EXPECT_GT(contacts, 50.0);
  // Dropped 50 mm above the disc onto a bed of two layers, it sinks into the bed.
  EXPECT_LT(first.at("final_height_m_" + std::to_string(wp)), 0.035);

  const auto second = figures(vf::experiments::run_experiment(cfg, (dir / "b").string()));
  EXPECT_EQ(second.at("fill_reused"), 1.0);
  EXPECT_EQ(second.at("media_bodies"), first.at("media_bodies"));
  // The run that poured the fill and the run that reused it start from the same states and give
  // the same result to the bit (the first used to go on from its pour, with the pour's contact
  // springs, body order and clock, and went elsewhere).
  for (const char* key : {"fill_mass_kg", "settled_mean_media_height_m", "settled_mean_media_speed_m_s",
                          "largest_media_overlap_fraction"})
    EXPECT_EQ(second.at(key), first.at(key)) << key;
  for (const auto& [key, value] : first)
    if (key.rfind(hits, 0) == 0) EXPECT_EQ(second.at(key), value) << key;
  for (const char* file : {"workpiece_path.csv", "region_contacts.csv", "flow_profile.csv"})
    EXPECT_EQ(file_text(dir / "b" / file), file_text(dir / "a" / file)) << file;
  fs::remove_all(dir);
}

// A saved fill is reused only for the same physics: each input that shapes the settled bed
// changes its key, while the thread count and what follows the fill (disc speed, run length)
// do not. A stiffer contact or a longer settling used to reuse the bed poured for another.
TEST(MachineRun, FillKeyChangesWithEveryInputThatShapesTheBed) {
  using namespace vf::dem;
  using vf::experiments::fill_cache_key;
  const fs::path dir = fs::temp_directory_path() / ("vf_fill_key_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cfg = write_config(dir, "key.yaml", "  media: RS 07/15 ZS\n  media_mass: 2.0\n");
  const MaterialTable materials = load_materials(kRoot + "/config/materials.yaml");
  const Settings settings = load_settings(kRoot + "/config/dem.yaml");
  auto setup_with = [&](const std::vector<std::string>& set) {
    return vf::experiments::parse_machine_setup(YamlReader::open(cfg, set).child("machine"));
  };
  const auto setup = setup_with({});
  const MediaType media = load_media_type(setup.media_file, setup.media);
  const int mat = materials.id(media.material);
  const std::string base = fill_cache_key(setup, media.shape, mat, materials, settings, 1000);
  EXPECT_EQ(base, fill_cache_key(setup, media.shape, mat, materials, settings, 1000));

  // Not the bed's business.
  Settings threads = settings;
  threads.threads = 1;
  EXPECT_EQ(base, fill_cache_key(setup, media.shape, mat, materials, threads, 1000));
  EXPECT_EQ(base, fill_cache_key(setup_with({"machine.disc_speed_rpm=160", "machine.duration=5"}), media.shape, mat,
                                 materials, settings, 1000));

  // The bed's business.
  Settings stiffer = settings;
  stiffer.stiffness_factor *= 10;
  EXPECT_NE(base, fill_cache_key(setup, media.shape, mat, materials, stiffer, 1000));
  // Turning centred spheres changes a sphere bed's orientations; a clump turns either way.
  Settings turned = settings;
  turned.sphere_orientation = true;
  EXPECT_EQ(base, fill_cache_key(setup, media.shape, mat, materials, turned, 1000));
  const MediaType spheres = load_media_type(setup.media_file, "RS 11 G");
  const int sphere_mat = materials.id(spheres.material);
  EXPECT_NE(fill_cache_key(setup, spheres.shape, sphere_mat, materials, settings, 1000),
            fill_cache_key(setup, spheres.shape, sphere_mat, materials, turned, 1000));
  // Re-sorting the bodies in memory changes the pour by round-off.
  Settings unsorted = settings;
  unsorted.resort_steps = 0;
  EXPECT_NE(base, fill_cache_key(setup, media.shape, mat, materials, unsorted, 1000));
  EXPECT_NE(base, fill_cache_key(setup_with({"machine.settle_time=0.6"}), media.shape, mat, materials, settings, 1000));
  EXPECT_NE(base, fill_cache_key(setup_with({"machine.seed=2"}), media.shape, mat, materials, settings, 1000));
  EXPECT_NE(base, fill_cache_key(setup, media.shape, mat, materials, settings, 1001));
  MediaShapeParams finer = media.shape.params;
  finer.clump.sphere_count += 2;
  EXPECT_NE(base, fill_cache_key(setup, make_media_shape(finer), mat, materials, settings, 1000));
  MaterialTable slippery = materials;
  PairParams pair = materials.pair(mat, mat);
  pair.friction *= 0.5;
  slippery.set_pair(mat, mat, pair);
  EXPECT_NE(base, fill_cache_key(setup, media.shape, mat, slippery, settings, 1000));
  // A regenerated bowl of the same triangle count has the same file name and size.
  const fs::path meshes = dir / "meshes";
  fs::copy(kRoot + "/meshes", meshes);
  {
    std::fstream bowl(meshes / fs::path(setup.bowl.mesh_file).filename(), std::ios::in | std::ios::out | std::ios::binary);
    bowl.seekg(84 + 12);  // the first triangle's first vertex
    const char byte = static_cast<char>(bowl.get());
    bowl.seekp(84 + 12);
    bowl.put(static_cast<char>(byte ^ 1));
  }
  const auto moved = setup_with({"machine.meshes_dir=" + meshes.string()});
  EXPECT_EQ(fs::file_size(moved.bowl.mesh_file), fs::file_size(setup.bowl.mesh_file));
  EXPECT_NE(base, fill_cache_key(moved, media.shape, mat, materials, settings, 1000));
  fs::remove_all(dir);
}

// Released five layers at a time, a fill of five layers is in the bowl in well under half the
// simulated time of one layer at a time, without deep overlaps although each layer falls
// further, and settles into a bed as dense within 3 % (mean height of the media; seen 2 %
// higher, a layer landing on one still moving, against 0.03 % between seeds of single layers).
TEST(MachineRun, PouringLayersTogetherSettlesTheSameBedFaster) {
  const fs::path dir = fs::temp_directory_path() / ("vf_pour_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string run = "  settle_time: 0.3\n  spin_up_time: 0.0\n  duration: 0.0\n";
  const std::string fill = "  media: RS 11 G\n  media_mass: 5.0\n";
  const auto one = figures(vf::experiments::run_experiment(write_config(dir, "one.yaml", fill, run), (dir / "a").string()));
  const auto batch = figures(vf::experiments::run_experiment(
      write_config(dir, "five.yaml", fill + "  pour_layers: 5\n", run), (dir / "b").string()));
  EXPECT_EQ(batch.at("fill_reused"), 0.0);  // a fill poured differently is not the same fill
  EXPECT_EQ(batch.at("media_bodies"), one.at("media_bodies"));
  EXPECT_LT(batch.at("pour_simulated_seconds"), 0.5 * one.at("pour_simulated_seconds"));
  EXPECT_NEAR(batch.at("settled_mean_media_height_m"), one.at("settled_mean_media_height_m"),
              0.03 * one.at("settled_mean_media_height_m"));
  EXPECT_LT(one.at("largest_media_overlap_fraction"), 0.01);
  EXPECT_LT(batch.at("largest_media_overlap_fraction"), 0.01);
  // Nothing ran after the fill, so there is no speed of the machine phase to report.
  EXPECT_EQ(one.count("compute_seconds_per_simulated_second"), 0u);
  EXPECT_EQ(one.at("stopped_on_request"), 0.0);
  fs::remove_all(dir);
}

// Asks the run to stop while it puts out frame `stop_at` of the turning phase (Ctrl-C in vf_run
// comes during a frame as often as between them), or from the start when `stop_at` is 0.
class StopAtFrame : public vf::experiments::FrameSink {
 public:
  explicit StopAtFrame(int stop_at) : stop_at_(stop_at), stop_(stop_at == 0) {}
  void on_layout(vf::dem::Simulation&, const vf::experiments::RunLayout&) override {
    frames = 0;   // the pour's frames do not count
    stop_ = stop_at_ == 0;
  }
  void write(const vf::dem::Simulation&) override { stop_ = ++frames == stop_at_ || stop_; }
  bool stop_requested() const override { return stop_; }
  int frames = 0;   // since the last layout: with no workpiece, those of the turning phase

 private:
  int stop_at_;
  bool stop_;
};

// A long run can be followed and stopped: it logs its simulated time and the cost of each period,
// and a run stopped by its user ends at the next frame, writing its summary of the time it ran.
TEST(MachineRun, AStoppedRunReportsWhatItRanAndLoggedEachPeriod) {
  const fs::path dir = fs::temp_directory_path() / ("vf_machine_stop_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cfg = write_config(dir, "stop.yaml", "  media: RS 11 G\n  media_mass: 1.0\n",
                                       "  settle_time: 0.1\n  spin_up_time: 0.1\n  duration: 0.4\n"
                                       "  progress_period: 0.05\n  profile_window: 0.07\n");
  StopAtFrame sink(11);   // the first at the disc's first step, the 11th at 0.2 s
  std::vector<std::string> progress;
  const ExperimentResult r = vf::experiments::run_experiment(
      cfg, (dir / "out").string(), &sink, [&](const std::string& line) {
        if (line.find("per simulated second") != std::string::npos) progress.push_back(line);
      }, {"output_period=0.02"});
  EXPECT_EQ(sink.frames, 11);  // nothing put out after the stop
  const auto f = figures(r);
  EXPECT_NEAR(f.at("simulated_seconds_since_disc_start"), 0.2, 1e-4);  // ten frames of 0.02 s on
  EXPECT_EQ(f.at("stopped_on_request"), 1.0);
  bool noted = false;
  for (const std::string& n : r.notes) noted = noted || n.find("stopped on request") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_NE(file_text(dir / "out" / "summary.txt").find("stopped on request"), std::string::npos);
  // The flow profile of the last whole 0.07 s before the stop (blocks counted back from the
  // configured end at 0.5 s: 0.08 to 0.15 s after the disc started), not of none: three or four
  // frames of every medium.
  const std::string summary = file_text(dir / "out" / "summary.txt");
  EXPECT_NE(summary.find("flow_profile.csv and the bed tops cover t = 0.08"), std::string::npos) << summary;
  EXPECT_FALSE(std::isnan(f.at("bed_top_wall_m")));
  const long media = static_cast<long>(f.at("media_bodies"));
  const long frames = profile_samples(dir / "out") / media;
  EXPECT_EQ(profile_samples(dir / "out") % media, 0);
  EXPECT_GE(frames, 3);
  EXPECT_LE(frames, 4);
  // Stopped at 0.44 s, inside the last block (from 0.43 s): the whole one before it, not the one
  // frame of the last.
  StopAtFrame late(23);
  vf::experiments::run_experiment(cfg, (dir / "late").string(), &late, nullptr, {"output_period=0.02"});
  EXPECT_NE(file_text(dir / "late" / "summary.txt").find("cover t = 0.3"), std::string::npos)
      << file_text(dir / "late" / "summary.txt");
  EXPECT_GE(profile_samples(dir / "late") / media, 3);
  EXPECT_LE(profile_samples(dir / "late") / media, 4);
  // One line per 0.05 s of the 0.2 s run, each with the period's cost and the engine's pairs.
  ASSERT_EQ(progress.size(), 4u);
  EXPECT_NE(progress.back().find("0.200 of 0.500 s since the disc started"), std::string::npos) << progress.back();
  const std::size_t pairs = progress.back().find(" pairs");
  ASSERT_NE(pairs, std::string::npos);
  // The bodies of a bed one or two layers deep each touch or nearly touch a few others.
  EXPECT_GT(std::stol(progress.back().substr(progress.back().rfind(' ', pairs - 1))), f.at("media_bodies"))
      << progress.back();

  // Asked to stop before the disc started (while the fill settled): the fill, reused here, is all
  // there is to report.
  StopAtFrame at_once(0);
  const ExperimentResult early = vf::experiments::run_experiment(cfg, (dir / "early").string(), &at_once);
  const auto g = figures(early);
  EXPECT_EQ(g.at("fill_reused"), 1.0);
  EXPECT_EQ(g.at("stopped_on_request"), 1.0);
  EXPECT_EQ(g.count("simulated_seconds_since_disc_start"), 0u);
  EXPECT_EQ(at_once.frames, 0);
  EXPECT_NE(file_text(dir / "early" / "summary.txt").find("before the disc started"), std::string::npos);

  // Stopped at 0.04 s, in the second block: the first (to 0.01 s) began before the disc did, so
  // no whole one is there to average.
  StopAtFrame soon(3);
  const ExperimentResult second = vf::experiments::run_experiment(cfg, (dir / "soon").string(), &soon, nullptr,
                                                                  {"output_period=0.02"});
  EXPECT_NE(file_text(dir / "soon" / "summary.txt").find("flow_profile.csv has no samples"), std::string::npos)
      << file_text(dir / "soon" / "summary.txt");
  EXPECT_TRUE(std::isnan(figures(second).at("bed_top_wall_m")));
  fs::remove_all(dir);
}

// A sink that waits `pause` seconds during the second frame of each layout (of the pour, of the
// turning phase), as a paused session does, and says so (idle_seconds) when `tells` is set.
class PausingSink : public StopAtFrame {
 public:
  PausingSink(double pause, bool tells, int stop_at) : StopAtFrame(stop_at), pause_(pause), tells_(tells) {}
  void write(const vf::dem::Simulation& sim) override {
    StopAtFrame::write(sim);
    if (frames != 2) return;
    std::this_thread::sleep_for(std::chrono::duration<double>(pause_));
    waited_ += pause_;
  }
  double idle_seconds() const override { return tells_ ? waited_ : 0.0; }

 private:
  double pause_;
  bool tells_;
  double waited_ = 0.0;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The cost figures are the computation's: the time a paused session waits is not counted in
// them. Each is bounded by the run's whole wall-clock time less the pause, whatever the load.
TEST(MachineRun, APauseIsNotCountedAsComputation) {
  const fs::path dir = fs::temp_directory_path() / ("vf_machine_pause_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cfg = write_config(dir, "pause.yaml", "  media: RS 11 G\n  media_mass: 1.0\n",
                                       "  settle_time: 0.1\n  spin_up_time: 0.1\n  duration: 0.4\n"
                                       "  progress_period: 0.02\n");
  const double pause = 3.0;   // s
  // The pour, paused in its second frame; the run stops before the disc starts.
  PausingSink pour(pause, true, 0);
  auto start = std::chrono::steady_clock::now();
  const auto fill = figures(vf::experiments::run_experiment(cfg, (dir / "fill").string(), &pour, nullptr,
                                                            {"output_period=0.02"}));
  EXPECT_LE(fill.at("fill_compute_seconds"), seconds_since(start) - pause);
  EXPECT_EQ(pour.idle_seconds(), pause);   // the pour had its second frame

  // The turning phase from the saved fill, paused in its second frame and stopped at its third.
  const auto turning = [&](bool tells, double& wall, double& logged) {
    PausingSink sink(pause, tells, 3);
    logged = 0.0;   // s of computation, summed over the progress lines (one per 0.02 s)
    start = std::chrono::steady_clock::now();
    const auto f = figures(vf::experiments::run_experiment(
        cfg, (dir / "out").string(), &sink, [&](const std::string& line) {
          const std::size_t per = line.find(" s of computation per simulated second");
          if (per != std::string::npos) logged += 0.02 * std::stod(line.substr(line.rfind(' ', per - 1)));
        }, {"output_period=0.02"}));
    wall = seconds_since(start);
    EXPECT_EQ(f.at("fill_reused"), 1.0);   // no pour, so no pause but the one of the turning phase
    EXPECT_NEAR(f.at("simulated_seconds_since_disc_start"), 0.04, 1e-4);
    return f.at("compute_seconds_per_simulated_second") * f.at("simulated_seconds_since_disc_start");
  };
  double wall = 0.0, logged = 0.0;
  const double told = turning(true, wall, logged);
  EXPECT_LE(told, wall - pause);
  EXPECT_LE(logged, wall - pause);
  EXPECT_GT(logged, 0.0);
  const double not_told = turning(false, wall, logged);
  EXPECT_GE(not_told, pause);   // the same wait, not told, is counted
  EXPECT_GE(logged, pause);
  fs::remove_all(dir);
}

TEST(MachineRun, BadPourSettingsAreRefusedByName) {
  const fs::path dir = fs::temp_directory_path() / ("vf_pour_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string fill = "  media: RS 11 G\n  media_mass: 2.0\n";
  for (const std::string bad : {"  pour_layers: 2.5\n", "  pour_layers: 0\n", "  profile_bins: 7.5\n",
                                "  progress_period: 0\n"}) {
    const std::string cfg = write_config(dir, "bad.yaml", fill + bad);
    try {
      vf::experiments::run_experiment(cfg, (dir / "out").string());
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const std::exception& e) {
      const std::string key = bad.substr(2, bad.find(':') - 2);
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(fs::exists(dir / "fills"));  // refused before anything was poured
  fs::remove_all(dir);
}
