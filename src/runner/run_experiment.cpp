// vf_run: runs one experiment config offline and says where its results are.
//   vf_run CONFIG.yaml [--out DIR] [--no-bag]
#include <csignal>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>

#include "bag_writer.hpp"
#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/experiments/experiment.hpp"

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

struct Interrupted {};

// Passes frames to the bag and stops the run (through an exception) after Ctrl-C, so that
// everything recorded so far is closed cleanly.
class StoppableSink : public vf::experiments::FrameSink {
 public:
  explicit StoppableSink(vf::runner::BagWriter* bag) : bag_(bag) {}
  void write(const vf::dem::Simulation& sim) override {
    if (bag_) bag_->write(sim);
    if (g_interrupted) throw Interrupted{};
  }

 private:
  vf::runner::BagWriter* bag_;
};

std::string default_out_dir(const std::string& config) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "results/" + std::filesystem::path(config).stem().string() + "-" + stamp;
}

int usage() {
  std::cerr << "usage: vf_run CONFIG.yaml [--out DIR] [--no-bag]\n"
               "  runs the experiment in CONFIG (config/experiments/*.yaml) and writes\n"
               "  results.csv, summary.txt (and for bowl_fill: timeseries.csv, final_state.csv,\n"
               "  experiment.bag) into DIR (default results/<config>-<time>/)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config, out;
  bool bag = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--no-bag") bag = false;
    else if (a == "-h" || a == "--help") return usage();
    else if (config.empty() && a[0] != '-') config = a;
    else return usage();
  }
  if (config.empty()) return usage();
  if (out.empty()) out = default_out_dir(config);
  std::signal(SIGINT, [](int) { g_interrupted = 1; });
  std::signal(SIGTERM, [](int) { g_interrupted = 1; });

  try {
    std::filesystem::create_directories(out);
    std::unique_ptr<vf::runner::BagWriter> writer;
    if (bag) writer = std::make_unique<vf::runner::BagWriter>(out + "/experiment.bag");
    StoppableSink sink(writer.get());
    vf::experiments::ExperimentResult r;
    try {
      std::string last;
      r = vf::experiments::run_experiment(config, out, &sink, [&last](const std::string& line) {
        if (line != last) std::cout << "dem: " << line << std::endl;
        last = line;
      });
    } catch (const Interrupted&) {
      if (writer) writer->close();
      std::cerr << "interrupted: the bag recorded so far is closed at " << out << "/experiment.bag\n";
      return 130;
    }
    std::cout << "experiment " << r.experiment << " (" << config << ")\n" << vf::experiments::format_result(r);
    if (writer && writer->frames() > 0) {
      writer->close();
      r.files.push_back(out + "/experiment.bag");
      std::cout << "bag: " << writer->frames() << " frames of /media/poses and /clock\n";
    } else if (writer) {
      writer->close();
      std::filesystem::remove(out + "/experiment.bag");
    }
    std::cout << "results in " << out << ":\n";
    for (const std::string& f : r.files) std::cout << "  " << f << '\n';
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
