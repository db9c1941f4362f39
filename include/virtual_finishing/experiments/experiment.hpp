// Virtual experiments: an experiment config (config/experiments/*.yaml) names its type, the
// materials and engine settings, and its own parameters; running it prints and writes the
// measured quantities next to the configured ones.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/settings.hpp"
#include "virtual_finishing/dem/simulation.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"
#include "virtual_finishing/experiments/run_layout.hpp"

namespace vf::experiments {

// One measured quantity against the value the configuration put in.
struct Measurement {
  std::string label;       // e.g. "ceramic on steel, h0 = 0.1 m"
  std::string quantity;    // e.g. "restitution"
  double configured = 0.0;
  double measured = 0.0;
  double relative_error() const { return (measured - configured) / configured; }
};

struct ExperimentResult {
  std::string experiment;               // type, e.g. "drop_test"
  std::vector<Measurement> measurements;
  std::vector<std::pair<std::string, double>> figures;  // named results, e.g. {"fill_mass_kg", 30.0}
  std::vector<std::string> files;       // what was written
  std::vector<std::string> notes;       // lines for the person reading the result
};

// Receives the state of a running simulation at a fixed period of simulated time
// (the offline runner writes it to a bag, the simulator node publishes it; the core knows
// nothing of ROS). Throwing from a call stops the run there.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Before the first frame, and again whenever a workpiece joins (bodies listed in the layout
  // may still be on their way in, as while pouring) or the run goes on in another simulation (a
  // machine run pours its fill in one of its own); the sink may attach contact observers here.
  virtual void on_layout(dem::Simulation& /*sim*/, const RunLayout& /*layout*/) {}
  virtual void write(const dem::Simulation& sim) = 0;
  // After the last step, while the simulation still exists.
  virtual void on_end(const dem::Simulation& /*sim*/) {}
  // Asked by a machine run once its fill is made and after each frame while the disc turns: true
  // ends the run there as if its duration were over, so that a long run stopped by its user still
  // reports what it ran. (The calibration runs are short and stop, as every run while it pours,
  // by a throw from write; a sink should throw only while it has not been asked, and serves one run.)
  virtual bool stop_requested() const { return false; }
  // Wall-clock seconds the sink has spent waiting on its user (a paused session) since it was
  // made, a sum that never decreases: the runs' cost figures leave out what it grew by.
  virtual double idle_seconds() const { return 0.0; }
};

// Calls a sink every `period` of simulated time, from the first tick on.
class FrameClock {
 public:
  FrameClock(FrameSink* sink, double period) : sink_(sink), period_(period) {}
  void tick(const dem::Simulation& sim);

 private:
  FrameSink* sink_;
  double period_;
  double next_ = -1.0;
};

// The layout of a calibration run: every body a sphere of `name`, every wall a plate at rest.
RunLayout calibration_layout(const dem::Simulation& sim, const std::string& name);

// What every experiment gets: its own config section, materials, settings, output folder.
struct ExperimentInput {
  dem::YamlReader params;        // the section named after the experiment type
  dem::MaterialTable materials;
  dem::Settings settings;
  std::string output_dir;        // empty: write no files
  FrameSink* sink = nullptr;
  double sink_period = 0.02;     // s of simulated time between frames
  std::function<void(const std::string&)> log;  // progress lines (the chosen timestep, ...)
};

// A machine run that became unstable once the disc turned: what it ran until then is in `result`,
// and written like a finished run's (summary.txt says where it stopped and why), so that a long
// run's recordings are not lost. A caller that only needs the error catches dem::InstabilityError.
class UnstableRun : public dem::InstabilityError {
 public:
  UnstableRun(const std::string& what, ExperimentResult partial)
      : InstabilityError(what), result(std::move(partial)) {}
  ExperimentResult result;
};

// Reads the config (with `overrides`, see YamlReader::open), runs the experiment it names,
// writes results.csv and summary.txt (and config_used.yaml when there are overrides); throws
// UnstableRun after writing them for a machine run that stopped unstable.
ExperimentResult run_experiment(const std::string& config_path, const std::string& output_dir,
                                FrameSink* sink = nullptr,
                                std::function<void(const std::string&)> log = nullptr,
                                const std::vector<std::string>& overrides = {});

ExperimentResult run_drop_test(const ExperimentInput& in);
ExperimentResult run_incline(const ExperimentInput& in);
ExperimentResult run_pendulum(const ExperimentInput& in);
ExperimentResult run_bowl_fill(const ExperimentInput& in);
ExperimentResult run_machine(const ExperimentInput& in);

// "label  quantity  configured  measured  error" lines, for the terminal and summary.txt.
std::string format_result(const ExperimentResult& r);

}  // namespace vf::experiments
