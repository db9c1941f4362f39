#include "virtual_finishing/diagnose/dem_population.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>

#include <omp.h>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/fingerprint.hpp"
#include "virtual_finishing/dem/number_text.hpp"
#include "virtual_finishing/dem/settings.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"
#include "virtual_finishing/experiments/contact_stream.hpp"
#include "virtual_finishing/experiments/experiment.hpp"
#include "virtual_finishing/experiments/machine_setup.hpp"

namespace vf::diagnose {

namespace fs = std::filesystem;

namespace {

double region_area(const dem::TriangleMesh& mesh, const std::string& region) {
  double a = 0;
  for (int t = 0; t < mesh.size(); ++t) {
    if (!region.empty() && (mesh.region.empty() || mesh.region_names[mesh.region[t]] != region)) continue;
    a += 0.5 * (mesh.vertex(t, 1) - mesh.vertex(t, 0)).cross(mesh.vertex(t, 2) - mesh.vertex(t, 0)).norm();
  }
  return a;
}

// Collects the pieces' contacts while the machine runs.
class Collector : public experiments::FrameSink {
 public:
  Collector() : stream_(1.0, "contact_body") {}
  void on_layout(dem::Simulation& sim, const experiments::RunLayout& layout) override {
    this->layout = layout;
    // A machine run pours its fill in a simulation of its own, then runs in another.
    if (&sim != observed_) sim.add_observer(&stream_);
    observed_ = &sim;
    stream_.set_layout(sim, layout);
    for (const auto& p : layout.pieces) {
      if (p.type != "sensor" || p.surface_wall < 0) continue;
      const dem::TriangleMesh& mesh = sim.walls()[p.surface_wall].mesh;
      contact_body_share = region_area(mesh, "contact_body") / region_area(mesh, "");
    }
  }
  void write(const dem::Simulation&) override { take(); }
  void on_end(const dem::Simulation& sim) override {
    take();
    bodies_lost = sim.lost_bodies();
  }

  std::vector<experiments::PieceContact> contacts;
  experiments::RunLayout layout;
  double contact_body_share = 0;  // contact body area / case area
  int bodies_lost = 0;            // by the run (not the pour: a body lost there is lost again in the run)

 private:
  void take() {
    auto c = stream_.take_contacts();
    contacts.insert(contacts.end(), c.begin(), c.end());
    stream_.take_loads();
  }
  experiments::ContactStream stream_;
  const dem::Simulation* observed_ = nullptr;
};

double baseline_stiffness_factor(const std::string& experiment) {
  const dem::YamlReader root = dem::YamlReader::open(experiment);
  dem::Settings s;
  if (root.has("dem")) s = dem::load_settings(dem::resolve_path(experiment, root.text("dem")));
  if (root.has("dem_overrides")) s = dem::parse_settings(root.child("dem_overrides"), s);
  return s.stiffness_factor;
}

// The values of the experiment and of every file it names (materials, engine, machine, media,
// workpieces), each document as YAML writes it back: a changed value is another baseline, an
// edited comment or layout is not (keyed by the text, a comment edit threw the DEM's runs away).
std::string baseline_text(const std::string& experiment) {
  std::stringstream text;
  auto add_values = [&](const dem::YamlReader& file) { text << YAML::Dump(file.node()) << '\x1f'; };
  auto add = [&](const std::string& file) { add_values(dem::YamlReader::open(file)); };
  const dem::YamlReader root = dem::YamlReader::open(experiment);
  add_values(root);
  for (const char* key : {"materials", "dem"})
    if (root.has(key)) add(dem::resolve_path(experiment, root.text(key)));
  if (root.has("machine")) {
    const dem::YamlReader m = root.child("machine");
    for (const char* key : {"machine", "media_file", "workpieces_file"})
      if (m.has(key)) add(dem::resolve_path(experiment, m.text(key)));
  }
  return text.str();
}

// f_k of the request's run: its own, or the baseline's.
double run_stiffness_factor(const PopulationRequest& r) {
  return r.run_stiffness_factor > 0 ? r.run_stiffness_factor : baseline_stiffness_factor(r.baseline_experiment);
}

// What the request's run changes in the baseline experiment.
std::vector<std::string> run_overrides(const PopulationRequest& r) {
  std::vector<std::string> o = {"machine.media=" + r.media, "machine.disc_speed_rpm=" + dem::number_text(r.disc_speed_rpm),
                                "dem_overrides.stiffness_factor=" + dem::number_text(run_stiffness_factor(r)),
                                "machine.seed=" + std::to_string(r.seed)};
  if (r.engine_threads > 0) o.push_back("dem_overrides.threads=" + std::to_string(r.engine_threads));
  o.insert(o.end(), r.overrides.begin(), r.overrides.end());
  return o;
}

// The bytes of the meshes the run uses (bowl, disc, pieces): a mesh regenerated from another
// config is another machine though every YAML value stayed. The machine is read as the run has
// it (its overrides of machine.*, e.g. the media type the baseline may leave to the run).
std::string mesh_text(const PopulationRequest& r) {
  if (!dem::YamlReader::open(r.baseline_experiment).has("machine")) return "";
  std::vector<std::string> machine_overrides;
  for (const std::string& o : run_overrides(r))
    if (o.rfind("machine.", 0) == 0) machine_overrides.push_back(o);
  const dem::YamlReader root = dem::YamlReader::open(r.baseline_experiment, machine_overrides);
  const experiments::MachineSetup setup = experiments::parse_machine_setup(root.child("machine"));
  std::vector<std::string> meshes = {setup.bowl.mesh_file, setup.disc.mesh_file};
  for (const experiments::WorkpieceDrop& w : setup.workpieces)
    if (std::find(meshes.begin(), meshes.end(), w.mesh_file) == meshes.end()) meshes.push_back(w.mesh_file);
  std::string text;
  for (const std::string& mesh : meshes) {
    try {
      text += "mesh " + dem::hex_text(dem::file_fingerprint(mesh)) + '\x1f';
    } catch (const dem::ConfigError& e) {
      throw dem::ConfigError(r.baseline_experiment + ": a mesh of its machine: " + e.what());
    }
  }
  return text;
}

}  // namespace

std::string population_cache_name(const PopulationRequest& r) {
  std::stringstream text;
  // The number changes when the engine's results do (7: a re-sort on the step after the
  // workpieces joined the run misplaced the bed's pair history).
  text << "population 7|" << baseline_text(r.baseline_experiment) << mesh_text(r) << '|' << r.media << '|'
       << dem::number_text(r.disc_speed_rpm) << '|' << dem::number_text(run_stiffness_factor(r)) << '|' << r.seed;
  for (const std::string& o : r.overrides) text << '|' << o;
  std::string safe = r.setting;
  for (char& c : safe)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return safe + "_seed" + std::to_string(r.seed) + "_" + dem::hex_text(dem::fnv1a(text.str())) + ".csv";
}

ContactPopulation dem_population(const PopulationRequest& r, const std::function<void(const std::string&)>& log) {
  const double fk_base = baseline_stiffness_factor(r.baseline_experiment);
  const double fk_run = run_stiffness_factor(r);
  const std::string cached = r.cache_dir.empty() ? "" : (fs::path(r.cache_dir) / population_cache_name(r)).string();
  if (!cached.empty() && fs::exists(cached)) {
    ContactPopulation p = read_population(cached);
    const std::string lost =
        p.bodies_lost > 0 ? " (bodies its run lost over the bowl's wall: " + std::to_string(p.bodies_lost) + ")" : "";
    if (log) log("population of " + r.setting + " (seed " + std::to_string(r.seed) + ") from " + cached + lost);
    return p;
  }
  const std::vector<std::string> overrides = run_overrides(r);
  std::string changed;
  for (const std::string& o : r.overrides) changed += ", " + o;
  Collector collector;
  if (log) log("DEM run of " + r.setting + " (seed " + std::to_string(r.seed) + changed + ")");
  // Several runs log at once (dem_populations): each line says which run it is from.
  const std::string tag = r.setting + ", seed " + std::to_string(r.seed) + ": ";
  experiments::run_experiment(r.baseline_experiment, "", &collector,
                              log ? [&](const std::string& line) { log(tag + line); }
                                  : std::function<void(const std::string&)>(), overrides);
  ContactPopulation p;
  p.setting = r.setting;
  p.stiffness_rescale = fk_base / fk_run;
  p.bodies_lost = collector.bodies_lost;
  const dem::YamlReader root = dem::YamlReader::open(r.baseline_experiment, overrides);
  p.simulated_time = root.child("machine").positive("duration");
  long on_case = 0;
  for (const auto& c : collector.contacts) {
    const auto& piece = collector.layout.pieces[c.piece];
    if (c.media_type.empty()) continue;  // pieces touching each other
    if (piece.type == "sensor") {
      ++on_case;
      const double v = c.effective_mass > 0 ? std::sqrt(2.0 * c.work_loading / c.effective_mass) : 0.0;
      p.sensor.push_back({c.region == "contact_body", c.duration, c.peak_normal_force, v, c.stiffness,
                          c.effective_mass, c.damping_ratio});
    } else if (c.region == "measured_face") {
      p.face.push_back({c.point.x(), c.work_loading, c.work_sliding, c.point.y()});
    }
  }
  // The measured face spans x and y in [-edge/2, edge/2] in the piece frame.
  const dem::YamlReader machine = root.child("machine");
  const dem::YamlReader pieces = dem::YamlReader::open(dem::resolve_path(r.baseline_experiment, machine.text("workpieces_file")));
  const double edge = pieces.child("workpiece").positive("cube_edge");
  for (FaceContact& f : p.face) f.x_w += 0.5 * edge, f.y_w += 0.5 * edge;
  p.face_width = edge;
  p.faces = 0;
  for (const auto& piece : collector.layout.pieces) p.faces += piece.type != "sensor" ? 1 : 0;
  p.faces = std::max(1, p.faces);
  if (!(collector.contact_body_share > 0))
    throw dem::ConfigError(r.baseline_experiment + ": the sensor of the DEM run has no 'contact_body' region (or no sensor)");
  p.contact_body_rate = on_case * collector.contact_body_share / p.simulated_time;
  if (p.sensor.empty()) throw dem::ConfigError(r.baseline_experiment + ": the DEM run of " + r.setting +
                                               " gave no media contact on the sensor (is a sensor in machine.workpieces?)");
  if (!cached.empty()) {
    fs::create_directories(r.cache_dir);
    write_population(cached, p);
  }
  return p;
}

std::vector<ContactPopulation> dem_populations(const std::vector<PopulationRequest>& requests, int parallel,
                                               const std::function<void(const std::string&)>& log) {
  std::map<unsigned long, std::vector<std::size_t>> by_seed;
  for (std::size_t i = 0; i < requests.size(); ++i) by_seed[requests[i].seed].push_back(i);
  std::vector<std::vector<std::size_t>> groups;
  for (auto& [seed, members] : by_seed) groups.push_back(std::move(members));
  const int cores = std::max(1, omp_get_num_procs());
  const int workers = std::max(1, std::min<int>(parallel > 0 ? parallel : cores, static_cast<int>(groups.size())));
  const int engine_threads = workers > 1 ? std::max(1, cores / workers) : 0;

  std::vector<ContactPopulation> out(requests.size());
  std::vector<std::exception_ptr> failures(requests.size());
  std::mutex log_mutex;
  const std::function<void(const std::string&)> locked_log = [&](const std::string& line) {
    if (!log) return;
    std::lock_guard<std::mutex> lock(log_mutex);
    log(line);
  };
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};  // after a failure no new group starts: the error comes soon
  auto work = [&] {
    for (std::size_t g; !failed && (g = next++) < groups.size();)
      for (std::size_t i : groups[g]) {
        PopulationRequest r = requests[i];
        if (r.engine_threads == 0) r.engine_threads = engine_threads;
        try {
          out[i] = dem_population(r, locked_log);
        } catch (...) {
          failures[i] = std::current_exception();
          failed = true;
          break;  // the rest of the group would meet the same fill
        }
      }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error& e) {
      // Each worker takes the next group when it is free, so fewer workers still make every run.
      locked_log("DEM stage: " + std::to_string(pool.size() + 1) + " runs at a time instead of " +
                 std::to_string(workers) + " (no further thread: " + e.what() + ")");
      break;
    }
  }
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& f : failures)
    if (f) std::rethrow_exception(f);
  return out;
}

std::vector<std::vector<ContactPopulation>> setting_runs(const DiagnoseConfig& c,
                                                         const std::vector<RecordedSetting>& settings,
                                                         unsigned long first_seed, int runs,
                                                         const std::function<void(const std::string&)>& log,
                                                         const std::vector<std::string>& overrides) {
  std::vector<PopulationRequest> requests;
  for (const RecordedSetting& s : settings)
    for (int k = 0; k < runs; ++k)
      requests.push_back({c.baseline, s.name, s.media, s.disc_speed_rpm, c.run_stiffness_factor, first_seed + k, c.cache_dir,
                          0, overrides});
  std::vector<ContactPopulation> flat = dem_populations(requests, c.population_parallel, log);
  std::vector<std::vector<ContactPopulation>> out(settings.size());
  for (std::size_t i = 0; i < flat.size(); ++i) out[i / runs].push_back(std::move(flat[i]));
  return out;
}

}  // namespace vf::diagnose
