#include "virtual_finishing/experiments/experiment.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::experiments {

using dem::YamlReader;

namespace {

// results.csv and summary.txt in `output_dir` (none when it is empty), added to r.files.
void write_result_files(ExperimentResult& r, const std::string& config_path, const std::string& output_dir) {
  if (output_dir.empty()) return;
  const std::string csv = output_dir + "/results.csv";
  std::ofstream out(csv);
  out << "label,quantity,configured,measured,relative_error\n";
  for (const Measurement& m : r.measurements)
    out << '"' << m.label << "\"," << m.quantity << ',' << m.configured << ',' << m.measured << ','
        << m.relative_error() << '\n';
  r.files.push_back(csv);
  const std::string txt = output_dir + "/summary.txt";
  std::ofstream(txt) << "experiment: " << r.experiment << " (" << config_path << ")\n" << format_result(r);
  r.files.push_back(txt);
}

}  // namespace

ExperimentResult run_experiment(const std::string& config_path, const std::string& output_dir, FrameSink* sink,
                                std::function<void(const std::string&)> log,
                                const std::vector<std::string>& overrides) {
  const YamlReader root = YamlReader::open(config_path, overrides);
  root.only_keys({"experiment", "materials", "dem", "dem_overrides", "output_period", "drop_test", "incline",
                  "pendulum", "bowl_fill", "machine", "rolling_friction"});
  const std::string type = root.text("experiment");
  ExperimentInput in{root.has(type) ? root.child(type) : YamlReader(YAML::Node(YAML::NodeType::Map), config_path, type),
                     dem::load_materials(dem::resolve_path(config_path, root.text("materials"))),
                     dem::Settings(), output_dir, sink, root.positive("output_period", 0.02), std::move(log)};
  // One rolling friction for every pair, replacing the materials file's (issue 5's rolling
  // resistance, which the diagnosis runs the machine with at several values).
  if (root.has("rolling_friction")) in.materials.set_rolling_friction(root.in_range("rolling_friction", 0.0, 1.0, 0.0));
  if (root.has("dem")) in.settings = dem::load_settings(dem::resolve_path(config_path, root.text("dem")));
  if (root.has("dem_overrides")) in.settings = dem::parse_settings(root.child("dem_overrides"), in.settings);
  if (!output_dir.empty()) std::filesystem::create_directories(output_dir);
  if (!output_dir.empty() && !overrides.empty()) {
    std::ofstream used(output_dir + "/config_used.yaml");
    used << "# " << config_path << " with";
    for (const std::string& o : overrides) used << ' ' << o;
    used << "\n" << YAML::Dump(root.node()) << '\n';
  }

  ExperimentResult r;
  try {
    if (type == "drop_test") r = run_drop_test(in);
    else if (type == "incline") r = run_incline(in);
    else if (type == "pendulum") r = run_pendulum(in);
    else if (type == "bowl_fill") r = run_bowl_fill(in);
    else if (type == "machine") r = run_machine(in);
    else root.fail("experiment", "'" + type + "' is not an experiment (drop_test, incline, pendulum, bowl_fill, machine)");
  } catch (UnstableRun& e) {
    write_result_files(e.result, config_path, output_dir);
    throw;
  }
  write_result_files(r, config_path, output_dir);
  return r;
}

void FrameClock::tick(const dem::Simulation& sim) {
  if (!sink_) return;
  if (next_ < 0.0) next_ = sim.time();
  if (sim.time() + 0.5 * sim.timestep() < next_) return;
  sink_->write(sim);
  next_ += period_;
}

RunLayout calibration_layout(const dem::Simulation& sim, const std::string& name) {
  RunLayout layout;
  const dem::SphereStore& s = sim.spheres();
  layout.media.push_back({name, s.size() > 0 ? 2.0 * s.radius[0] : 0.0, 0, sim.bodies().size()});
  for (int w = 0; w < static_cast<int>(sim.walls().size()); ++w) layout.walls.push_back({"world", w, ""});
  return layout;
}

std::string format_result(const ExperimentResult& r) {
  std::ostringstream s;
  char line[512];
  if (!r.measurements.empty()) {
    std::snprintf(line, sizeof line, "%-44s %-12s %12s %12s %9s\n", "case", "quantity", "configured", "measured", "error");
    s << line;
  }
  for (const Measurement& m : r.measurements) {
    std::snprintf(line, sizeof line, "%-44s %-12s %12.5g %12.5g %8.2f%%\n", m.label.c_str(), m.quantity.c_str(),
                  m.configured, m.measured, 100.0 * m.relative_error());
    s << line;
  }
  for (const auto& [name, value] : r.figures) {
    std::snprintf(line, sizeof line, "%-44s %.6g\n", name.c_str(), value);
    s << line;
  }
  for (const std::string& n : r.notes) s << n << '\n';
  return s.str();
}

}  // namespace vf::experiments
