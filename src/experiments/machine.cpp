// The machine run (issue 3): fill the bowl with a mass of one media type (or reuse the settled
// fill saved by an earlier run), start the disc, drop workpieces or the force sensor in, run,
// and record the flow, the workpiece paths and the contacts on their surface regions.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>

#include <sys/resource.h>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/media_config.hpp"
#include "virtual_finishing/dem/mesh_body.hpp"
#include "virtual_finishing/dem/number_text.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/dem/space_filling_order.hpp"
#include "virtual_finishing/dem/state_file.hpp"
#include "virtual_finishing/experiments/experiment.hpp"
#include "virtual_finishing/experiments/flow_profile.hpp"
#include "virtual_finishing/experiments/machine_setup.hpp"

namespace vf::experiments {

using namespace vf::dem;

namespace {

// Contacts on the workpieces' surface regions, summed over the run (contacts that ended).
class RegionTally : public ContactObserver {
 public:
  struct Totals {
    long contacts = 0;
    double peak_force_sum = 0.0;   // N
    double work_sum = 0.0;         // J, loading work
    double duration_sum = 0.0;     // s
  };
  explicit RegionTally(const Simulation& sim) : sim_(sim) {}
  void on_contact_ended(const ContactRecord& r) override {
    if (r.last.mesh < 0 || r.last.body_b < 0) return;
    const TriangleMesh& m = sim_.walls()[r.last.mesh].mesh;
    Totals& t = totals[{r.last.body_b, m.region_names[m.region[r.last.triangle]]}];
    ++t.contacts;
    t.peak_force_sum += r.last.peak_normal_force;
    t.work_sum += r.last.work_loading;
    t.duration_sum += r.duration();
  }
  std::map<std::pair<int, std::string>, Totals> totals;

 private:
  const Simulation& sim_;
};

// tf frame of the k-th dropped piece: "sensor" (then "sensor_1", ...), or "workpiece_<k>".
std::string piece_frame(const std::vector<WorkpieceDrop>& drops, std::size_t k) {
  if (drops[k].type != "sensor") return "workpiece_" + std::to_string(k);
  int earlier = 0;
  for (std::size_t i = 0; i < k; ++i) earlier += drops[i].type == "sensor" ? 1 : 0;
  return earlier == 0 ? "sensor" : "sensor_" + std::to_string(earlier);
}

// The bowl and the disc; returns the disc's wall index.
int add_machine_walls(Simulation& sim, const MachineSetup& setup) {
  add_wall(sim, setup.bowl);
  return add_wall(sim, setup.disc);
}

// Wall-clock seconds of computation since the clock was made: the time the sink spent waiting on
// its user (a paused session) is left out, so that the cost figures stay those of the run.
class ComputeClock {
 public:
  explicit ComputeClock(const FrameSink* sink) : sink_(sink), wall_start_(now()), idle_start_(idle()) {}
  double seconds() const {
    return std::chrono::duration<double>(now() - wall_start_).count() - (idle() - idle_start_);
  }

 private:
  static std::chrono::steady_clock::time_point now() { return std::chrono::steady_clock::now(); }
  double idle() const { return sink_ ? sink_->idle_seconds() : 0.0; }
  const FrameSink* sink_;
  std::chrono::steady_clock::time_point wall_start_;
  double idle_start_;
};

// Pours `count` bodies into the machine and lets them settle with the disc at rest, in a
// simulation of its own, and saves the settled states as the fill (when `fill_file` is set).
// The run then starts from these states exactly as a later run starts from the saved fill, so
// the run that pours and every run that reuses its fill give the same result (continuing the
// pour's own simulation kept its contact springs, body order and clock, and went elsewhere).
std::vector<BodyState> pour_and_settle(const ExperimentInput& in, const MachineSetup& setup, const MediaType& media,
                                       int media_mat, double density, long count, const RunLayout& layout,
                                       const std::string& fill_file, const std::string& fill_key,
                                       ExperimentResult& r) {
  Simulation pour(in.materials, in.settings);
  pour.set_logger(in.log);
  add_machine_walls(pour, setup);
  if (in.sink) in.sink->on_layout(pour, layout);
  const ComputeClock pour_clock(in.sink);
  pour_fill(pour, media.shape, media_mat, density, static_cast<int>(count), setup, in.sink, in.sink_period, in.log);
  r.figures.push_back({"pour_simulated_seconds", pour.time()});
  if (in.log) in.log("settling for " + number_text(setup.settle_time) + " s");
  pour.run_until(pour.time() + setup.settle_time);
  r.figures.push_back({"fill_compute_seconds", pour_clock.seconds()});
  std::vector<BodyState> settled = body_states(pour, 0, static_cast<int>(count));
  if (!fill_file.empty()) {
    save_states(fill_file, fill_key, pour.time(), settled);
    r.notes.push_back("settled fill saved to " + fill_file);
  }
  return settled;
}

// The settled media, added along a space-filling curve: the saved order is the order of
// pouring, and the force loops run much faster when neighbours in the bed are neighbours in memory.
void add_settled_media(Simulation& sim, const std::vector<BodyState>& states, const MediaType& media, int media_mat,
                       double density) {
  std::vector<Vec3> at;
  for (const BodyState& s : states) at.push_back(s.position);
  for (int k : space_filling_order(at, media.shape.mass.equivalent_diameter)) {
    const BodyState& s = states[k];
    BodySpec b = make_media_body(media.shape, media_mat, density, Vec3::Zero());
    b.position = s.position;
    b.orientation = s.orientation;
    b.velocity = s.velocity;
    b.angular_velocity = s.angular_velocity;
    sim.add_body(b);
  }
  sim.initialize();
}

// A line every `period` of simulated time: how far the run is, and what the last period cost, so
// that a long run shows whether it slows down as the bed mixes (more pairs, more rebuilds).
class ProgressLog {
 public:
  // `clock` is the run's, timing its computation from the disc's start.
  ProgressLog(const Simulation& sim, const ComputeClock& clock, double period, double t_end,
              std::function<void(const std::string&)> log)
      : period_(period), t_start_(sim.time()), t_end_(t_end), next_(sim.time() + period), log_(std::move(log)),
        rebuilds_(sim.neighbors().rebuild_count()), t_last_(sim.time()), clock_(clock),
        computed_last_(clock.seconds()) {}

  void tick(const Simulation& sim) {
    if (!log_ || sim.time() + 0.5 * sim.timestep() < next_) return;
    while (next_ <= sim.time() + 0.5 * sim.timestep()) next_ += period_;
    const double computed = clock_.seconds();
    char line[200];
    std::snprintf(line, sizeof line,
                  "t = %.3f s, %.3f of %.3f s since the disc started: %.1f s of computation per simulated "
                  "second over the last %.3f s, %d neighbour-list rebuilds, %d pairs",
                  sim.time(), sim.time() - t_start_, t_end_ - t_start_,
                  (computed - computed_last_) / (sim.time() - t_last_), sim.time() - t_last_,
                  sim.neighbors().rebuild_count() - rebuilds_, sim.neighbors().pairs());
    log_(line);
    rebuilds_ = sim.neighbors().rebuild_count();
    t_last_ = sim.time();
    computed_last_ = computed;
  }

 private:
  double period_, t_start_, t_end_, next_;
  std::function<void(const std::string&)> log_;
  int rebuilds_;
  double t_last_;
  const ComputeClock& clock_;
  double computed_last_;
};

// Where a run stopped before its end (`how`: "on request" by its user, or "unstable") ended, and
// what its results then cover (`profile`: its flow profile).
std::string stop_note(const std::string& how, double t, double t_disc, double t_drop, const MachineSetup& setup,
                      const FlowProfile& profile) {
  const std::string stopped = "stopped " + how;
  char line[300];
  if (t <= t_disc)
    return stopped + " before the disc started: the fill is made, nothing ran after it";
  if (setup.workpieces.empty())
    std::snprintf(line, sizeof line, " at t = %.3f s, %.3f s after the disc started (of %g s configured)", t,
                  t - t_disc, setup.spin_up_time + setup.duration);
  else if (t < t_drop)
    std::snprintf(line, sizeof line, " at t = %.3f s, %.3f s into the spin-up, before the workpieces dropped", t,
                  t - t_disc);
  else
    std::snprintf(line, sizeof line, " at t = %.3f s, %.3f s after the drop (of %g s configured)", t, t - t_drop,
                  setup.duration);
  std::string note = stopped + line;
  if (profile.samples() == 0) {
    note += "; flow_profile.csv has no samples: no whole profile_window (" + number_text(setup.profile_window) +
            " s, counted back from the configured end) lies between the disc's start and the stop";
  } else {
    std::snprintf(line, sizeof line, "; flow_profile.csv and the bed tops cover t = %.3f to %.3f s, the last whole "
                  "profile_window before the stop", profile.from, profile.to);
    note += line;
  }
  return note + "; every other figure covers the time run";
}

}  // namespace

ExperimentResult run_machine(const ExperimentInput& in) {
  const MachineSetup setup = parse_machine_setup(in.params);
  ExperimentResult r;
  r.experiment = "machine";
  const MediaType media = load_media_type(setup.media_file, setup.media, [&](const std::string& line) {
    if (in.log) in.log(line);
    r.notes.push_back(line);
  });
  const int media_mat = in.materials.id(media.material);
  const double density = in.materials.material(media_mat).density;
  const long count = media_count_for_mass(media.shape, density, setup.media_mass);

  Simulation sim(in.materials, in.settings);
  sim.set_logger(in.log);
  const int disc = add_machine_walls(sim, setup);
  const std::string fill_key = fill_cache_key(setup, media.shape, media_mat, in.materials, in.settings, count);
  const std::string fill_file = setup.fill_cache.empty() ? "" : setup.fill_cache + "/" + fill_file_name(fill_key);

  RunLayout layout;
  layout.media.push_back({media.name, media.shape.mass.equivalent_diameter, 0, static_cast<int>(count)});
  layout.walls.push_back({"world", 0, setup.bowl.mesh_file});
  layout.walls.push_back({"disc", disc, setup.disc.mesh_file});
  // The fill: from the cache, or poured in layers and settled with the disc at rest.
  const bool reused = !fill_file.empty() && std::filesystem::exists(fill_file);
  const std::vector<BodyState> settled =
      reused ? load_states(fill_file, fill_key)
             : pour_and_settle(in, setup, media, media_mat, density, count, layout, fill_file, fill_key, r);
  if (reused) r.notes.push_back("fill reused from " + fill_file);
  if (in.sink) in.sink->on_layout(sim, layout);
  add_settled_media(sim, settled, media, media_mat, density);
  r.figures.push_back({"media_bodies", static_cast<double>(count)});
  // The fill is weighed, not counted: a body that tunnelled through the disc or the wall is not in
  // it. The mean height says how densely the bed has settled, the speeds how still it was when the
  // disc started (the settling is a fixed time, so say what it left).
  double mass_in_bowl = 0.0, height_sum = 0.0, speed_sum = 0.0, speed_max = 0.0;
  const double below_disc = setup.disc.transform.translation.z() - 0.5 * media.shape.mass.equivalent_diameter;
  for (int b = 0; b < count; ++b) {
    const Vec3& p = sim.bodies().position[b];
    if (std::hypot(p.x(), p.y()) <= setup.bowl_radius && p.z() >= below_disc) mass_in_bowl += sim.bodies().mass[b];
    height_sum += p.z();
    const double speed = sim.bodies().velocity[b].norm();
    speed_sum += speed;
    speed_max = std::max(speed_max, speed);
  }
  r.figures.push_back({"fill_mass_kg", mass_in_bowl});
  r.figures.push_back({"largest_media_overlap_fraction", sim.largest_sphere_overlap()});
  r.figures.push_back({"settled_mean_media_height_m", height_sum / count});
  r.figures.push_back({"settled_mean_media_speed_m_s", speed_sum / count});
  r.figures.push_back({"settled_largest_media_speed_m_s", speed_max});
  r.figures.push_back({"fill_reused", reused ? 1.0 : 0.0});

  // Start the disc, let the flow develop, drop the workpieces in.
  MeshMotion spin = setup.disc.motion;
  spin.kind = MeshMotion::Kind::Rotation;
  spin.start_time = sim.time();
  spin.speed_rpm = setup.disc_speed_rpm;
  sim.set_wall_motion(disc, spin);
  const double t_drop = sim.time() + setup.spin_up_time;
  sim.reset_largest_overlap();
  if (in.log) {
    char line[160];
    std::snprintf(line, sizeof line, "disc at %s min^-1 from t = %.3f s; ", number_text(setup.disc_speed_rpm).c_str(),
                  sim.time());
    char drop[60];
    std::snprintf(drop, sizeof drop, "workpieces drop at t = %.3f s", t_drop);
    in.log(line + std::string(setup.workpieces.empty() ? "no workpieces" : drop));
  }
  std::vector<int> pieces;
  RegionTally tally(sim);
  sim.add_observer(&tally);
  std::ofstream path;
  if (!in.output_dir.empty()) {
    path.open(in.output_dir + "/workpiece_path.csv");
    path << "time_s,workpiece,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,media_contacts\n";
    r.files.push_back(in.output_dir + "/workpiece_path.csv");
  }
  const double t_end = t_drop + setup.duration;
  FlowWindows flow(setup.profile_bins, setup.bowl_radius, t_end, setup.profile_window);
  double next_frame = sim.time();
  const ComputeClock clock(in.sink);
  const double sim_start = sim.time();
  ProgressLog progress(sim, clock, setup.progress_period, t_end, in.log);
  const auto running = [&] { return sim.time() + 0.5 * sim.timestep() < t_end; };
  // A stop asked for while the fill settled (no frames there) ends the run with its fill.
  bool stopped = in.sink && in.sink->stop_requested();
  // Why the run became unstable (empty while it is not): it ends there, with its results, and
  // says so by UnstableRun after they are made.
  std::string unstable;
  while (!stopped && running()) {
    if (pieces.size() < setup.workpieces.size() && sim.time() >= t_drop) {
      for (const WorkpieceDrop& w : setup.workpieces) {
        const int material = in.materials.id(w.material);
        const MeshBody body = make_mesh_body(load_stl(w.mesh_file, {}), material,
                                             in.materials.material(material).density, w.collision_radius,
                                             w.position, w.orientation);
        const int b = add_mesh_body(sim, body);
        sim.watch_body(b);
        pieces.push_back(b);
        const Quat to_principal = body.mass.principal_to_shape.conjugate();
        layout.pieces.push_back({piece_frame(setup.workpieces, pieces.size() - 1), w.type, b,
                                 static_cast<int>(sim.walls().size()) - 1, w.mesh_file,
                                 -(to_principal * body.mass.center), to_principal});
      }
      if (in.sink) in.sink->on_layout(sim, layout);
    }
    try {
      sim.step();
    } catch (const InstabilityError& e) {
      unstable = e.what();
      break;
    }
    progress.tick(sim);
    if (sim.time() + 0.5 * sim.timestep() < next_frame) continue;
    next_frame += in.sink_period;
    if (in.sink) in.sink->write(sim);
    flow.add(sim, static_cast<int>(count));
    for (std::size_t k = 0; k < pieces.size() && path.is_open(); ++k) {
      const int b = pieces[k];
      int touching = 0;
      for (int s = 0; s < sim.spheres().size(); ++s)
        for (int c = 0; c < sim.wall_contact_count(s); ++c)
          touching += sim.walls()[sim.wall_contact(s, c).mesh].body == b ? 1 : 0;
      const Vec3& x = sim.bodies().position[b];
      const Vec3& v = sim.bodies().velocity[b];
      path << sim.time() << ',' << k << ',' << x.x() << ',' << x.y() << ',' << x.z() << ',' << v.x() << ','
           << v.y() << ',' << v.z() << ',' << touching << '\n';
    }
    // Frame by frame, so that a running job's progress can be read and a stopped one keeps its path.
    if (path.is_open() && !pieces.empty()) path.flush();
    // After the frame is out, so that the bag, the path and the summary end at the same time (a
    // stop in the last frame is too late to stop anything).
    stopped = running() && in.sink && in.sink->stop_requested();
  }

  if (in.sink) in.sink->on_end(sim);
  const FlowProfile profile = flow.result(!stopped && unstable.empty());
  const double compute_seconds = clock.seconds();
  // Speed of the machine phase (disc turning, fill done): wall-clock less the sink's waits, so it
  // varies between runs.
  // A run that only makes its fill has no machine phase to time.
  if (sim.time() > sim_start) {
    r.figures.push_back({"compute_seconds_per_simulated_second", compute_seconds / (sim.time() - sim_start)});
    r.figures.push_back({"simulated_seconds_since_disc_start", sim.time() - sim_start});
  }
  r.figures.push_back({"stopped_on_request", stopped ? 1.0 : 0.0});
  r.figures.push_back({"stopped_unstable", unstable.empty() ? 0.0 : 1.0});
  r.figures.push_back({"largest_overlap_fraction_since_disc_start", sim.largest_overlap_fraction()});
  if (stopped) r.notes.push_back(stop_note("on request", sim.time(), sim_start, t_drop, setup, profile));
  if (!unstable.empty()) {
    r.notes.push_back(stop_note("unstable", sim.time(), sim_start, t_drop, setup, profile));
    r.notes.push_back(unstable);
  }
  r.figures.push_back({"spheres", static_cast<double>(sim.spheres().size())});
  r.figures.push_back({"bodies_lost", static_cast<double>(sim.lost_bodies())});
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);   // ru_maxrss: KiB on Linux
  r.figures.push_back({"peak_resident_memory_MB", usage.ru_maxrss / 1024.0});
  if (!in.output_dir.empty()) {
    std::ofstream prof(in.output_dir + "/flow_profile.csv");
    prof << "radius_m,mean_tangential_speed_m_s,mean_vertical_speed_m_s,bed_top_m,samples\n";
    for (int k = 0; k < setup.profile_bins; ++k) {
      const double rc = (k + 0.5) * setup.bowl_radius / setup.profile_bins;
      const double n = std::max<long>(1, profile.count[k]);
      prof << rc << ',' << profile.tangential[k] / n << ',' << profile.vertical[k] / n << ',' << profile.top[k] << ','
           << profile.count[k] << '\n';
    }
    r.files.push_back(in.output_dir + "/flow_profile.csv");
    std::ofstream regions(in.output_dir + "/region_contacts.csv");
    regions << "workpiece,region,contacts,mean_peak_normal_force_N,loading_work_J,mean_duration_s\n";
    for (const auto& [key, t] : tally.totals)
      regions << key.first << ',' << key.second << ',' << t.contacts << ',' << t.peak_force_sum / std::max(1L, t.contacts)
              << ',' << t.work_sum << ',' << t.duration_sum / std::max(1L, t.contacts) << '\n';
    r.files.push_back(in.output_dir + "/region_contacts.csv");
  }
  r.figures.push_back({"bed_top_centre_m", profile.top.front()});
  r.figures.push_back({"bed_top_wall_m", profile.top.back()});
  for (const auto& [key, t] : tally.totals) {
    r.figures.push_back({"contacts_" + std::to_string(key.first) + "_" + key.second, static_cast<double>(t.contacts)});
    r.figures.push_back({"mean_peak_force_N_" + std::to_string(key.first) + "_" + key.second,
                         t.peak_force_sum / std::max(1L, t.contacts)});
  }
  for (int b : pieces) {
    const Vec3& x = sim.bodies().position[b];
    r.figures.push_back({"final_height_m_" + std::to_string(b), x.z()});
  }
  char line[160];
  std::snprintf(line, sizeof line, "%ld steps, %.3f s simulated, %d neighbour-list rebuilds", sim.steps(), sim.time(),
                sim.neighbors().rebuild_count());
  r.notes.push_back(line);
  if (!unstable.empty()) throw UnstableRun(unstable, std::move(r));
  return r;
}

}  // namespace vf::experiments
