// vf_run: runs one experiment config offline, with the force sensor and the roughness predictor
// in the same process, and writes the session's bag (the same topics as a live session).
//   vf_run CONFIG.yaml [--out DIR] [--no-bag] [--set KEY=VALUE ...] [--sensor-set KEY=VALUE ...] [--session FILE] [--sensor FILE] [--predictor FILE]
#include <csignal>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>

#include "../nodes/node_params.hpp"
#include "session_params.hpp"
#include "session_pipeline.hpp"
#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"
#include "virtual_finishing/experiments/experiment.hpp"
#include "virtual_finishing/predict/predictor_config.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace {

using vf::dem::YamlReader;

volatile std::sig_atomic_t g_interrupted = 0;

struct Interrupted {};

// Stops the run after Ctrl-C, having put out the last slice, so that everything recorded so far
// is closed cleanly (SimRecorder::stop_requested: a machine run ends itself, any other run is
// stopped here by an exception).
class StoppableRecorder : public vf::nodes::SimRecorder<vf::runner::SessionOut> {
 public:
  using SimRecorder::SimRecorder;
  void write(const vf::dem::Simulation& sim) override {
    SimRecorder::write(sim);
    if (must_throw()) {
      finish(sim);
      throw Interrupted{};
    }
  }

 protected:
  bool stop_wanted() const override { return g_interrupted; }
};

std::string default_out_dir(const std::string& config) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "results/" + std::filesystem::path(config).stem().string() + "-" + stamp;
}

int usage() {
  std::cerr << "usage: vf_run CONFIG.yaml [--out DIR] [--no-bag] [--set KEY=VALUE ...] [--sensor-set KEY=VALUE ...] [--session FILE] [--sensor FILE] [--predictor FILE]\n"
               "  runs the experiment in CONFIG (config/experiments/*.yaml) with the force sensor and the\n"
               "  roughness predictor, and writes results.csv, summary.txt, session.bag (the topics of a live\n"
               "  session), and where a sensor or workpiece ran: sensor.log, sensor_summary.csv, profile_*.csv\n"
               "  into DIR (default results/<config>-<time>/). Node parameters come from --session (default\n"
               "  config/session.yaml), the sensor and predictor models from config/sensor.yaml, predictor.yaml.\n"
               "  --set machine.disc_speed_rpm=160 changes one key of CONFIG (repeatable; a map sets the keys it\n"
               "  names and keeps the others: --set 'dem_overrides={fluid: {density: 1000, level: 0.03}}'),\n"
               "  --sensor-set one of the sensor file (e.g. sensor.repetitions=2)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config, out;
  std::string session = VF_CONFIG_DIR "/session.yaml", sensor_file = VF_CONFIG_DIR "/sensor.yaml",
              predictor_file = VF_CONFIG_DIR "/predictor.yaml";
  std::vector<std::string> overrides, sensor_overrides;
  bool bag = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--no-bag") bag = false;
    else if (a == "--set" && i + 1 < argc) overrides.push_back(argv[++i]);
    else if (a == "--sensor-set" && i + 1 < argc) sensor_overrides.push_back(argv[++i]);
    else if (a == "--session" && i + 1 < argc) session = argv[++i];
    else if (a == "--sensor" && i + 1 < argc) sensor_file = argv[++i];
    else if (a == "--predictor" && i + 1 < argc) predictor_file = argv[++i];
    else if (a == "-h" || a == "--help") return usage();
    else if (config.empty() && a[0] != '-') config = a;
    else return usage();
  }
  if (config.empty()) return usage();
  if (out.empty()) out = default_out_dir(config);
  // The first Ctrl-C asks the run to stop cleanly (a settling fill finishes first); a second one
  // ends the program at once.
  std::signal(SIGINT, [](int) {
    g_interrupted = 1;
    std::signal(SIGINT, SIG_DFL);
  });
  std::signal(SIGTERM, [](int) { g_interrupted = 1; });

  try {
    const vf::sensor::SensorConfig sensor = vf::nodes::sensor_config(sensor_file, sensor_overrides);
    const vf::predict::PredictorConfig predictor = vf::predict::load_predictor_config(predictor_file);
    const vf::nodes::RecorderPeriods periods = vf::runner::read_recorder_periods(session, sensor);
    overrides.push_back(periods.frame_period_override());
    std::filesystem::create_directories(out);
    const std::string bag_file = out + "/session.bag";
    rosbag::Bag session_bag;
    if (bag) {
      session_bag.open(bag_file, rosbag::bagmode::Write);
      session_bag.setCompression(rosbag::compression::LZ4);
    }
    vf::nodes::SensorPipeline sensor_chain(sensor, out);
    vf::nodes::PredictorPipeline predictor_chain(predictor, out, vf::runner::read_publish_period(session));
    vf::runner::SessionOut outlet(bag ? &session_bag : nullptr, sensor_chain, predictor_chain);
    StoppableRecorder recorder(outlet, periods);
    recorder.set_experiment(YamlReader::open(config, overrides).text("experiment"));

    // The sensor's and predictor's last output, the bag closed, and what was written listed.
    const auto report = [&](vf::experiments::ExperimentResult& r) {
      sensor_chain.finish(outlet);
      predictor_chain.publish(outlet);
      std::cout << "experiment " << r.experiment << " (" << config << ")\n" << vf::experiments::format_result(r);
      if (bag) {
        session_bag.close();
        r.files.push_back(bag_file);
        std::cout << "bag: " << outlet.messages() << " messages\n";
      }
      if (!sensor_chain.summaries().empty() || std::filesystem::exists(sensor_chain.log_file())) {
        r.files.push_back(sensor_chain.log_file());
        r.files.push_back(sensor_chain.summary_file());
      }
      for (const std::string& f : predictor_chain.profile_files()) r.files.push_back(f);
      std::cout << "results in " << out << ":\n";
      for (const std::string& f : r.files) std::cout << "  " << f << '\n';
    };
    vf::experiments::ExperimentResult r;
    try {
      std::string last;
      r = vf::experiments::run_experiment(config, out, &recorder, [&last](const std::string& line) {
        if (line != last) std::cout << "dem: " << line << std::endl;
        last = line;
      }, overrides);
    } catch (const Interrupted&) {
      sensor_chain.finish(outlet);
      predictor_chain.publish(outlet);
      if (bag) session_bag.close();
      std::cerr << "interrupted: the bag recorded so far is closed at " << bag_file << "\n";
      return 130;
    } catch (vf::experiments::UnstableRun& e) {
      report(e.result);
      std::cerr << "error: " << e.what() << "\nthe results above cover the time run until then\n";
      return 3;
    }
    report(r);
    if (recorder.stopped()) {
      std::cerr << "interrupted: the results above cover the time run\n";
      return 130;
    }
    return 0;
  } catch (const vf::dem::ConfigError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  } catch (const vf::dem::InstabilityError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
