// Speed benchmark of the DEM core on the case "cdf-spheres" (/work/shared/bench/CASE.md):
// monodisperse spheres in a cylindrical wall on a flat disc that turns at 140 min^-1.
//
//   vf_bench_spheres [--n N ...] [--threads T ...] [--meshes DIR] [--scale S] [--seed K] [--same-depth]
//                    [--disc-rpm R]
//
// For every N (default 5000 and 17000) and every thread count (default 1 and 2): fill, settle
// 14,000 steps with the disc at rest, spin up 28,000 steps, then time 20,000 steps and report
// particle-steps per second = N x steps / wall time of the timed phase, plus the physics check
// quantities of CASE.md, sampled through the timed phase and averaged over its last half.
// --scale S multiplies all three step counts (0.05 for a smoke run). --seed K fills from
// another jitter: another realisation of the case.
// --same-depth leaves the case for the flat-cost question (issue 6: cost per particle-step
// flat from N = 5,000 to 100,000): wall, disc and fill radius are widened across by
// sqrt(N / 17,000), so that every N has the bed of N = 17,000 in the case's bowl (same depth),
// and the disc turns slower by the same factor, so that its rim moves at the case's speed (at
// 140 min^-1 a 0.34 m disc throws spheres so hard that they sink half their size into it).
// --disc-rpm R sets the disc's speed instead (a narrow bowl at the rim speed throws its spheres
// outward harder, 79 m/s^2 at N = 5,000 against 43 in the case, into the soft disc's edge).
//
// The LIGGGHTS figures printed for comparison were measured on another day (CASE.md), not in
// this run; the ratios against them are only indicative on a shared machine.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "virtual_finishing/dem/random.hpp"
#include "virtual_finishing/dem/bodies.hpp"
#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/dem/settings.hpp"
#include "virtual_finishing/dem/simulation.hpp"

namespace fs = std::filesystem;
using vf::dem::Vec3;

namespace {

// ---- The case (CASE.md); nothing here is tuned. ----
constexpr double kDiameter = 0.011;           // m
constexpr double kRadius = 0.5 * kDiameter;   // m
constexpr double kDensity = 2520.0;           // kg/m^3
constexpr double kLattice = 0.0116;           // m, simple-cubic spacing
constexpr double kFillRadius = 0.194;         // m, lattice sites with r <= this
constexpr double kFirstLayerZ = 0.0058;       // m
constexpr double kJitter = 0.0002;            // m, per coordinate, uniform in [-j, j]
constexpr double kVelocitySigma = 0.05;       // m/s, per component
constexpr double kTimestep = 1.4e-5;          // s
constexpr double kDiscRpm = 140.0;            // min^-1
constexpr double kSkin = 0.25;                // of the largest diameter (0.00275 m)
constexpr double kWallRadius = 0.200;         // m, inner radius of wall.stl
constexpr double kDiscRadius = 0.199;         // m
constexpr long kSettleSteps = 14000;
constexpr long kSpinSteps = 28000;
constexpr long kTimedSteps = 20000;
constexpr std::uint64_t kSeed = 20261213;       // of the jitter and the velocities; --seed changes it
constexpr int kSameDepthN = 17000;            // --same-depth: the bed every N copies

// LIGGGHTS 3.8 on the 2-core development machine, measured 2026-12-13 (CASE.md).
struct SpeedRef { int n; int ranks; double median; double best; };
constexpr SpeedRef kSpeedRef[] = {
    {5000, 1, 3.4e6, 3.7e6}, {5000, 2, 6.1e6, 7.2e6}, {17000, 1, 3.5e6, 4.0e6}, {17000, 2, 5.7e6, 6.8e6}};
// Flow state at the end of the timed phase (LIGGGHTS, 2 ranks); rotational KE known for 17,000 only.
// The kinetic energy is LIGGGHTS's `compute ke`, which is translational only: CASE.md counts
// the rotational 0.368 J as part of the 0.739 J, but the LIGGGHTS runs of bench/compare_liggghts.py
// (thirty-seventh session, N = 17,000, 2 ranks) read ke + erotate/sphere = 1.10-1.17 J with
// 0.36-0.39 J rotational, as this engine does. CASE.md's runs had no `limitForce on` (see there).
struct FlowRef { int n; double mean_speed, mean_vt, ke_translational, ke_rot, z_max; };
constexpr FlowRef kFlowRef[] = {{17000, 0.118, 0.105, 0.739, 0.368, 0.170}, {5000, 0.876, 0.863, 3.66, -1.0, 0.084}};

const SpeedRef* speed_ref(int n, int threads) {
  for (const SpeedRef& r : kSpeedRef)
    if (r.n == n && r.ranks == threads) return &r;
  return nullptr;
}
const FlowRef* flow_ref(int n) {
  for (const FlowRef& r : kFlowRef)
    if (r.n == n) return &r;
  return nullptr;
}


// Lowest N sites of the simple-cubic lattice inside r <= 0.194 m: layer by layer from the
// bottom; within the (partial) top layer the sites nearest the axis first (ties by j, then i).
std::vector<Vec3> lattice_sites(int n, double fill_radius) {
  struct Site { int i, j; double r2; };
  std::vector<Site> layer;
  const int m = static_cast<int>(std::floor(fill_radius / kLattice)) + 1;
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i) {
      const double x = i * kLattice, y = j * kLattice;
      const double r2 = x * x + y * y;
      if (r2 <= fill_radius * fill_radius * (1.0 + 1e-12)) layer.push_back({i, j, r2});
    }
  std::sort(layer.begin(), layer.end(), [](const Site& a, const Site& b) {
    if (a.r2 != b.r2) return a.r2 < b.r2;
    return a.j != b.j ? a.j < b.j : a.i < b.i;
  });
  std::vector<Vec3> sites;
  sites.reserve(n);
  for (int k = 0; static_cast<int>(sites.size()) < n; ++k) {
    std::vector<Site> part(layer.begin(), layer.begin() + std::min<std::size_t>(layer.size(), n - sites.size()));
    // Store each layer in lattice order (j, i) so that neighbours stay near in memory.
    std::sort(part.begin(), part.end(), [](const Site& a, const Site& b) { return a.j != b.j ? a.j < b.j : a.i < b.i; });
    for (const Site& s : part) sites.emplace_back(s.i * kLattice, s.j * kLattice, kFirstLayerZ + k * kLattice);
  }
  return sites;
}

int sites_per_layer(double fill_radius) {
  int count = 0;
  const int m = static_cast<int>(std::floor(fill_radius / kLattice)) + 1;
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i) {
      const double x = i * kLattice, y = j * kLattice;
      if (x * x + y * y <= fill_radius * fill_radius * (1.0 + 1e-12)) ++count;
    }
  return count;
}

// ---- Where the meshes are ----
bool is_repo_root(const fs::path& p) {
  std::ifstream f(p / "package.xml");
  if (!f) return false;
  std::stringstream s;
  s << f.rdbuf();
  return s.str().find("<name>virtual_finishing</name>") != std::string::npos;
}

fs::path find_repo_root_from(fs::path p) {
  std::error_code ec;
  p = fs::weakly_canonical(p, ec);
  for (; !p.empty(); p = p.parent_path()) {
    if (is_repo_root(p)) return p;
    if (p == p.root_path()) break;
  }
  return {};
}

// --meshes DIR, else ../shared/bench/meshes relative to the repository root, which is found
// from the working directory upwards, then from the executable's directory upwards.
fs::path find_mesh_dir(const std::string& given, std::string& tried) {
  if (!given.empty()) {
    tried = given;
    return given;
  }
  std::vector<fs::path> roots;
  std::error_code ec;
  const fs::path from_cwd = find_repo_root_from(fs::current_path(ec));
  if (!from_cwd.empty()) roots.push_back(from_cwd);
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path from_exe = find_repo_root_from(exe.parent_path());
    if (!from_exe.empty() && (roots.empty() || roots[0] != from_exe)) roots.push_back(from_exe);
  }
  for (const fs::path& r : roots) {
    const fs::path d = r.parent_path() / "shared" / "bench" / "meshes";
    tried += (tried.empty() ? "" : ", ") + d.string();
    if (fs::exists(d / "wall.stl") && fs::exists(d / "disc.stl")) return d;
  }
  if (roots.empty())
    tried = "(no virtual_finishing repository root found above the working directory or the executable)";
  return {};
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Across-scale of the bowl for N: 1 in the case, sqrt(N / 17,000) with --same-depth.
double lateral_scale(int n, bool same_depth) { return same_depth ? std::sqrt(double(n) / kSameDepthN) : 1.0; }

// The mesh widened across (x and y) by `lateral`; heights and normals' z stay.
vf::dem::TriangleMesh widened(vf::dem::TriangleMesh mesh, double lateral) {
  if (lateral == 1.0) return mesh;
  for (Vec3& v : mesh.vertices) v.head<2>() *= lateral;
  return vf::dem::make_mesh(mesh.name, mesh.vertices, mesh.triangles);
}

// ---- One run ----
// The flow state that the physics check compares (CASE.md, protocol step 4).
struct FlowState {
  double mean_speed = 0.0, mean_vt = 0.0, ke = 0.0, ke_rot = 0.0, z_max = 0.0, z_com = 0.0;
};

// The timed phase is sampled at its start, at its end, and at every step count (from the start
// of the run) that is a multiple of n_timed / kStateIntervals, as LIGGGHTS's thermo output samples
// it; the check compares the mean of the samples in its last kAveragedFraction. One snapshot is
// not enough: the bed's flow fluctuates from one moment to the next, and at N = 17,000 the end
// states of realisations of the same code spread by 10 % and more.
constexpr int kStateIntervals = 20;
constexpr double kAveragedFraction = 0.5;

struct Result {
  int n = 0;
  int threads = 0;
  bool ok = false;
  std::string error;
  long timed_steps = 0;
  double settle_s = 0.0, spin_s = 0.0, timed_s = 0.0;
  double rate = 0.0;            // particle-steps/s, timed phase
  int rebuilds_timed = 0;       // neighbour-list rebuilds in the timed phase
  FlowState averaged;           // mean of the samples from timed step averaged_from on
  long averaged_from = 0;
  int averaged_samples = 0;
  double z_min = 0.0, r_max = 0.0;            // sphere centres
  double wall_overlap_max = 0.0, disc_overlap_max = 0.0;  // m
  int below_disc = 0, outside_wall = 0;       // spheres that got through a mesh
  int sphere_contacts = 0;
};

struct Options {
  std::vector<int> n;
  std::vector<int> threads;
  std::string meshes;
  double scale = 1.0;
  bool same_depth = false;
  double disc_rpm = 0.0;  // min^-1; 0: the case's 140, or with --same-depth its rim speed
  std::uint64_t seed = kSeed;
};

// The 1-minute load average: on a 2-core machine other jobs spoil the 2-thread figures.
std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string one;
  if (!(f >> one)) return "?";
  return one;
}

long scaled(long steps, double scale) { return std::max(1L, std::lround(steps * scale)); }

FlowState flow_state(const vf::dem::Simulation& sim) {
  const auto& b = sim.bodies();
  const int nb = b.size();
  FlowState f;
  double sum_v = 0.0, sum_vt = 0.0, sum_mz = 0.0, sum_m = 0.0;
  f.z_max = -1e300;
  for (int i = 0; i < nb; ++i) {
    const Vec3& x = b.position[i];
    const Vec3& v = b.velocity[i];
    sum_v += v.norm();
    const double rho = std::hypot(x.x(), x.y());
    // Azimuthal velocity, positive in the sense the disc turns (+z, right hand).
    if (rho > 0.0) sum_vt += (-x.y() * v.x() + x.x() * v.y()) / rho;
    f.ke_rot += 0.5 * b.inertia[i].x() * b.angular_velocity[i].squaredNorm();  // spheres: isotropic inertia
    sum_mz += b.mass[i] * x.z();
    sum_m += b.mass[i];
    f.z_max = std::max(f.z_max, x.z());
  }
  f.mean_speed = sum_v / nb;
  f.mean_vt = sum_vt / nb;
  f.ke = sim.kinetic_energy();
  f.z_com = sum_mz / sum_m;
  return f;
}

FlowState mean_of(const std::vector<FlowState>& samples) {
  FlowState m;
  for (const FlowState& f : samples) {
    m.mean_speed += f.mean_speed;
    m.mean_vt += f.mean_vt;
    m.ke += f.ke;
    m.ke_rot += f.ke_rot;
    m.z_max += f.z_max;
    m.z_com += f.z_com;
  }
  const double k = 1.0 / samples.size();
  m.mean_speed *= k; m.mean_vt *= k; m.ke *= k; m.ke_rot *= k; m.z_max *= k; m.z_com *= k;
  return m;
}

// Whether spheres got through a mesh, and how deep they sink into it.
void measure_sanity(const vf::dem::Simulation& sim, int disc, int wall, double wall_radius, Result& r) {
  const auto& b = sim.bodies();
  const auto& s = sim.spheres();
  r.z_min = 1e300;
  r.r_max = 0.0;
  for (int i = 0; i < b.size(); ++i) {
    const Vec3& x = b.position[i];
    const double rho = std::hypot(x.x(), x.y());
    r.z_min = std::min(r.z_min, x.z());
    r.r_max = std::max(r.r_max, rho);
    if (x.z() < 0.0) ++r.below_disc;
    if (rho > wall_radius) ++r.outside_wall;
  }
  for (int i = 0; i < s.size(); ++i)
    for (int k = 0; k < sim.wall_contact_count(i); ++k) {
      const auto& c = sim.wall_contact(i, k);
      if (c.mesh == disc) r.disc_overlap_max = std::max(r.disc_overlap_max, c.overlap);
      if (c.mesh == wall) r.wall_overlap_max = std::max(r.wall_overlap_max, c.overlap);
    }
  r.sphere_contacts = sim.sphere_contact_count();
}

Result run_case(int n, int threads, const fs::path& mesh_dir, const Options& opt) {
  const double scale = opt.scale;
  const bool same_depth = opt.same_depth;
  Result r;
  const double lateral = lateral_scale(n, same_depth);
  r.n = n;
  r.threads = threads;
  const long n_settle = scaled(kSettleSteps, scale), n_spin = scaled(kSpinSteps, scale),
             n_timed = scaled(kTimedSteps, scale);
  r.timed_steps = n_timed;
  try {
    omp_set_num_threads(threads);

    vf::dem::MaterialTable materials;
    // Elastic constants are not used: every pair has an explicit stiffness (CASE.md).
    const int media = materials.add({"media", kDensity, 6.0e10, 0.25});
    const int pu = materials.add({"polyurethane", 1200.0, 2.5e7, 0.45});
    materials.set_pair(media, media, {0.41, 0.72, 0.0, 4.4e5});
    materials.set_pair(media, pu, {0.93, 0.76, 0.0, 1379.0});
    materials.set_pair(pu, pu, {0.5, 0.5, 0.0, 0.0});  // never used (both walls are meshes)

    vf::dem::Settings settings;
    settings.timestep = kTimestep;
    settings.threads = threads;
    settings.gravity = Vec3(0.0, 0.0, -9.81);
    settings.skin = kSkin;

    vf::dem::Simulation sim(materials, settings);

    vf::dem::Random rng(opt.seed);
    const std::vector<Vec3> sites = lattice_sites(n, kFillRadius * lateral);
    for (const Vec3& site : sites) {
      const Vec3 jitter(rng.uniform(-kJitter, kJitter), rng.uniform(-kJitter, kJitter), rng.uniform(-kJitter, kJitter));
      vf::dem::BodySpec spec = vf::dem::solid_sphere(kRadius, kDensity, media, site + jitter);
      spec.velocity = Vec3(rng.normal(), rng.normal(), rng.normal()) * kVelocitySigma;
      sim.add_body(spec);
    }

    const vf::dem::TriangleMesh wall_mesh =
        widened(vf::dem::load_stl((mesh_dir / "wall.stl").string(), vf::dem::MeshTransform{}), lateral);
    const vf::dem::TriangleMesh disc_mesh =
        widened(vf::dem::load_stl((mesh_dir / "disc.stl").string(), vf::dem::MeshTransform{}), lateral);
    const int wall = sim.add_wall(wall_mesh, pu);  // at rest
    vf::dem::MeshMotion spin;
    spin.kind = vf::dem::MeshMotion::Kind::Rotation;
    spin.axis_point = Vec3::Zero();
    spin.axis = Vec3::UnitZ();
    spin.speed_rpm = opt.disc_rpm > 0.0 ? opt.disc_rpm : kDiscRpm / lateral;
    spin.start_time = n_settle * kTimestep;  // at rest while settling
    const int disc = sim.add_wall(disc_mesh, pu, spin);

    sim.initialize();
    const std::string changed = (same_depth ? fmt(", bowl widened %.3f times", lateral) : std::string()) +
                                (opt.disc_rpm > 0.0 ? fmt(", disc at %g min^-1", opt.disc_rpm)
                                 : same_depth       ? std::string(", disc at the case's rim speed")
                                                    : std::string());
    std::printf("  N = %d, %d thread(s) (omp max %d)%s: dt = %.4g s (critical %.4g s, %s); %d + %d triangles; "
                "load average %s\n",
                n, threads, omp_get_max_threads(), changed.c_str(), sim.timestep(), sim.timestep_limit().timestep,
                sim.timestep_limit().pair.c_str(), wall_mesh.size(), disc_mesh.size(), load_average().c_str());
    std::fflush(stdout);

    using clock = std::chrono::steady_clock;
    auto seconds = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };

    auto t0 = clock::now();
    for (long k = 0; k < n_settle; ++k) sim.step();
    auto t1 = clock::now();
    r.settle_s = seconds(t0, t1);
    std::printf("    settle  %6ld steps  %8.2f s  (%.3g particle-steps/s, not timed)\n", n_settle, r.settle_s,
                n * double(n_settle) / r.settle_s);
    std::fflush(stdout);

    t0 = clock::now();
    for (long k = 0; k < n_spin; ++k) sim.step();
    t1 = clock::now();
    r.spin_s = seconds(t0, t1);
    std::printf("    spin-up %6ld steps  %8.2f s  (%.3g particle-steps/s, not timed)\n", n_spin, r.spin_s,
                n * double(n_spin) / r.spin_s);
    std::fflush(stdout);

    const int rebuilds0 = sim.neighbors().rebuild_count();
    sim.reset_step_times();
    // The state is sampled between steps, off the clock (LIGGGHTS samples by thermo output).
    const long every = std::max(1L, n_timed / kStateIntervals);
    r.averaged_from = std::lround((1.0 - kAveragedFraction) * n_timed);
    std::vector<FlowState> window;
    auto sample = [&](long step) {
      const FlowState f = flow_state(sim);
      std::printf("    STATE   timed step %6ld: mean speed %.4f m/s, mean tangential %.4f m/s, KE %.4g J (rot %.4g J), "
                  "z_max %.4f m, z_com %.4f m\n",
                  step, f.mean_speed, f.mean_vt, f.ke, f.ke_rot, f.z_max, f.z_com);
      if (step >= r.averaged_from) window.push_back(f);
    };
    sample(0);
    const long before = n_settle + n_spin;  // steps of the run before the timed phase
    for (long k = 0; k < n_timed;) {
      const long chunk = std::min(every - (before + k) % every, n_timed - k);
      t0 = clock::now();
      for (long j = 0; j < chunk; ++j) sim.step();
      t1 = clock::now();
      r.timed_s += seconds(t0, t1);
      k += chunk;
      sample(k);
    }
    r.averaged = mean_of(window);
    r.averaged_samples = static_cast<int>(window.size());
    r.rebuilds_timed = sim.neighbors().rebuild_count() - rebuilds0;
    r.rate = n * double(n_timed) / r.timed_s;
    std::printf("    TIMED   %6ld steps  %8.2f s  -> %.3g particle-steps/s (%d neighbour rebuilds, every %.1f steps; "
                "load average %s)\n",
                n_timed, r.timed_s, r.rate, r.rebuilds_timed,
                r.rebuilds_timed > 0 ? double(n_timed) / r.rebuilds_timed : 0.0, load_average().c_str());
    // The parts LIGGGHTS's timer breakdown names (Pair, Neigh; its Other holds the walls and the
    // integration), so that compare_liggghts.py can set them side by side.
    const vf::dem::StepTimes& parts = sim.step_times();
    const double per = 1e9 / (double(n) * n_timed);  // s -> ns per particle-step
    std::printf("    PARTS   ns per particle-step: pair %.1f, neighbour list %.1f, walls %.1f, other %.1f "
                "(sum %.1f of %.1f timed)\n",
                parts.pair * per, parts.neighbor * per, parts.wall * per, parts.other * per, parts.total() * per,
                r.timed_s * per);

    measure_sanity(sim, disc, wall, kWallRadius * lateral, r);
    const FlowState& a = r.averaged;
    std::printf("    state averaged over timed steps %ld-%ld (%d samples): mean speed %.4f m/s, mean tangential %.4f m/s, "
                "KE %.4g J (rot %.4g J), z_max %.4f m, z_com %.4f m\n",
                r.averaged_from, n_timed, r.averaged_samples, a.mean_speed, a.mean_vt, a.ke, a.ke_rot, a.z_max, a.z_com);
    std::printf("    sanity: centre z_min %.4f m, centre r_max %.4f m (+ radius = %.4f m; wall at %.3f m, disc edge %.3f m), "
                "below disc %d, outside wall %d, max overlap disc %.3f mm / wall %.3f mm, %d sphere contacts\n",
                r.z_min, r.r_max, r.r_max + kRadius, kWallRadius * lateral, kDiscRadius * lateral, r.below_disc, r.outside_wall,
                1e3 * r.disc_overlap_max, 1e3 * r.wall_overlap_max, r.sphere_contacts);
    std::fflush(stdout);
    r.ok = true;
  } catch (const vf::dem::InstabilityError& e) {
    r.error = std::string("InstabilityError: ") + e.what();
  } catch (const vf::dem::ConfigError& e) {
    r.error = std::string("ConfigError: ") + e.what();
  } catch (const std::exception& e) {
    r.error = std::string("error: ") + e.what();
  }
  if (!r.ok) {
    std::printf("    FAILED: %s\n", r.error.c_str());
    std::fflush(stdout);
  }
  return r;
}

[[noreturn]] void usage(int code) {
  std::printf(
      "usage: vf_bench_spheres [--n N ...] [--threads T ...] [--meshes DIR] [--scale S] [--seed K] [--same-depth]\n"
      "                        [--disc-rpm R]\n"
      "  --n N        sphere count (repeatable, or a comma list; default 5000 17000)\n"
      "  --threads T  OpenMP threads (repeatable, or a comma list; default 1 2)\n"
      "  --meshes DIR directory with wall.stl and disc.stl\n"
      "               (default: ../shared/bench/meshes relative to the repository root)\n"
      "  --scale S    multiplies the settle/spin-up/timed step counts 14000/28000/20000 (default 1)\n"
      "  --seed K     seed of the fill's jitter and velocities: another realisation of the case (default %llu)\n"
      "  --same-depth widens wall, disc and fill across by sqrt(N / 17000) and slows the disc by as much:\n"
      "               every N gets the bed depth and rim speed of N = 17000 (for the cost per\n"
      "               particle-step against N; not the case any more)\n"
      "  --disc-rpm R the disc's speed in min^-1 instead (not the case any more)\n",
      static_cast<unsigned long long>(kSeed));
  std::exit(code);
}

// Values after a flag: "--n 5000 17000", "--n 5000 --n 17000" and "--n 5000,17000" all work.
void take_ints(int argc, char** argv, int& i, std::vector<int>& out, const char* flag) {
  bool any = false;
  while (i + 1 < argc && argv[i + 1][0] != '-') {
    std::stringstream s(argv[++i]);
    std::string item;
    while (std::getline(s, item, ',')) {
      if (item.empty()) continue;
      char* end = nullptr;
      const long v = std::strtol(item.c_str(), &end, 10);
      if (*end != '\0' || v <= 0) {
        std::fprintf(stderr, "vf_bench_spheres: %s needs positive integers, got '%s'\n", flag, item.c_str());
        std::exit(2);
      }
      out.push_back(static_cast<int>(v));
      any = true;
    }
  }
  if (!any) {
    std::fprintf(stderr, "vf_bench_spheres: %s needs a value\n", flag);
    std::exit(2);
  }
}

// The number > 0 after a flag.
double take_positive(int argc, char** argv, int& i, const char* flag) {
  if (i + 1 >= argc) usage(2);
  char* end = nullptr;
  const double v = std::strtod(argv[++i], &end);
  if (*end != '\0' || !(v > 0.0)) {
    std::fprintf(stderr, "vf_bench_spheres: %s needs a number > 0, got '%s'\n", flag, argv[i]);
    std::exit(2);
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--n") {
      take_ints(argc, argv, i, o.n, "--n");
    } else if (a == "--threads") {
      take_ints(argc, argv, i, o.threads, "--threads");
    } else if (a == "--meshes") {
      if (i + 1 >= argc) usage(2);
      o.meshes = argv[++i];
    } else if (a == "--scale") {
      o.scale = take_positive(argc, argv, i, "--scale");
    } else if (a == "--seed") {
      if (i + 1 >= argc) usage(2);
      const std::string text = argv[++i];
      if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 19) {
        std::fprintf(stderr, "vf_bench_spheres: --seed needs a non-negative integer below 1e19, got '%s'\n", argv[i]);
        std::exit(2);
      }
      o.seed = std::strtoull(text.c_str(), nullptr, 10);
    } else if (a == "--same-depth") {
      o.same_depth = true;
    } else if (a == "--disc-rpm") {
      o.disc_rpm = take_positive(argc, argv, i, "--disc-rpm");
    } else if (a == "-h" || a == "--help") {
      usage(0);
    } else {
      std::fprintf(stderr, "vf_bench_spheres: unknown argument '%s'\n", a.c_str());
      usage(2);
    }
  }
  if (o.n.empty()) o.n = {5000, 17000};
  if (o.threads.empty()) o.threads = {1, 2};
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);

  std::string tried;
  const fs::path mesh_dir = find_mesh_dir(opt.meshes, tried);
  if (mesh_dir.empty() || !fs::exists(mesh_dir / "wall.stl") || !fs::exists(mesh_dir / "disc.stl")) {
    std::fprintf(stderr,
                 "vf_bench_spheres: the benchmark meshes wall.stl and disc.stl were not found (looked in: %s).\n"
                 "  They belong to the case /work/shared/bench (CASE.md); pass --meshes DIR, or run from inside the\n"
                 "  repository with the shared directory next to it (<repo>/../shared/bench/meshes).\n",
                 tried.c_str());
    return 2;
  }

  const int per_layer = sites_per_layer(kFillRadius);
  for (int n : opt.n) {
    const int layer = sites_per_layer(kFillRadius * lateral_scale(n, opt.same_depth));
    if (n > layer * 25) {  // 25 layers reach z = 0.29 m of the 0.3 m wall
      std::fprintf(stderr, "vf_bench_spheres: N = %d does not fit in the wall (%d sites per layer; --same-depth widens it)\n",
                   n, layer);
      return 2;
    }
  }

  const long n_settle = scaled(kSettleSteps, opt.scale), n_spin = scaled(kSpinSteps, opt.scale),
             n_timed = scaled(kTimedSteps, opt.scale);
  std::printf("vf_bench_spheres: case cdf-spheres (CASE.md), meshes %s\n", mesh_dir.string().c_str());
  std::printf("  d = %.0f mm, rho = %.0f kg/m^3, dt = %.3g s, disc %.0f min^-1, skin %.2f d; %d lattice sites per layer\n",
              kDiameter * 1e3, kDensity, kTimestep, kDiscRpm, kSkin, per_layer);
  std::printf("  steps: settle %ld, spin-up %ld, timed %ld (scale %g); seed %llu%s\n", n_settle, n_spin, n_timed, opt.scale,
              static_cast<unsigned long long>(opt.seed),
              opt.scale == 1.0 ? "" : "  -- NOT the full protocol: flow state not comparable to the reference");
  std::printf("  cores online: %d, omp_get_num_procs %d\n\n", static_cast<int>(std::thread::hardware_concurrency()),
              omp_get_num_procs());
  std::fflush(stdout);

  std::vector<Result> results;
  for (int n : opt.n)
    for (int t : opt.threads) results.push_back(run_case(n, t, mesh_dir, opt));

  std::printf("\n=== vf_bench_spheres summary (timed phase: %ld steps; scale %g) ===\n", n_timed, opt.scale);
  std::printf("%7s %3s %9s %12s | %12s %8s | %7s %7s %8s %8s %7s %7s | %7s %7s\n", "N", "thr", "wall_s",
              "p-steps/s", "LIGGGHTS med", "ratio", "v_mean", "v_tang", "KE_J", "KErot_J", "z_max", "z_com",
              "z_min", "r_max");
  for (const Result& r : results) {
    if (!r.ok) {
      std::printf("%7d %3d  FAILED: %s\n", r.n, r.threads, r.error.substr(0, 100).c_str());
      continue;
    }
    const SpeedRef* ref = speed_ref(r.n, r.threads);
    std::printf("%7d %3d %9.2f %12.3e | %12s %8s | %7.4f %7.4f %8.4f %8.4f %7.4f %7.4f | %7.4f %7.4f\n", r.n, r.threads,
                r.timed_s, r.rate, ref ? fmt("%.2e", ref->median).c_str() : "-",
                ref ? fmt("%.3f", r.rate / ref->median).c_str() : "-", r.averaged.mean_speed, r.averaged.mean_vt,
                r.averaged.ke, r.averaged.ke_rot, r.averaged.z_max, r.averaged.z_com, r.z_min, r.r_max);
  }
  std::printf("  ratio = this run / LIGGGHTS 3.8 median measured on ANOTHER DAY (2026-12-13, CASE.md), not in this run;\n"
              "  the LIGGGHTS loop times on this shared 2-core machine spread up to 40 %%. LIGGGHTS medians (best):\n");
  for (const SpeedRef& s : kSpeedRef)
    std::printf("    N = %5d, %d rank(s): %.2e (%.2e) particle-steps/s\n", s.n, s.ranks, s.median, s.best);
  std::printf("  LIGGGHTS flow state at the end of the timed phase (2 ranks, one snapshot; full protocol only), and this\n"
              "  run's flow state averaged over the last %.0f %% of its timed phase (v_mean ... z_com above):\n",
              100.0 * kAveragedFraction);
  for (const FlowRef& f : kFlowRef) {
    std::printf("    N = %5d: v_mean %.3f, v_tang %.3f m/s, translational KE %.3f J", f.n, f.mean_speed, f.mean_vt,
                f.ke_translational);
    if (f.ke_rot >= 0.0) std::printf(" (rot %.3f J)", f.ke_rot);
    std::printf(", z_max %.3f m\n", f.z_max);
  }
  for (const Result& r : results) {
    const FlowRef* f = flow_ref(r.n);
    if (!r.ok || !f) continue;
    const double ke_translational = r.averaged.ke - r.averaged.ke_rot;
    std::printf("    this run N = %5d, %d thr: v_mean %.3f, v_tang %.3f, translational KE %.3f, z_max %.3f  "
                "(/ LIGGGHTS: %.2f %.2f %.2f %.2f)%s\n",
                r.n, r.threads, r.averaged.mean_speed, r.averaged.mean_vt, ke_translational, r.averaged.z_max,
                r.averaged.mean_speed / f->mean_speed, r.averaged.mean_vt / f->mean_vt, ke_translational / f->ke_translational,
                r.averaged.z_max / f->z_max,
                opt.scale == 1.0 ? "" : "  [scaled run: not comparable]");
  }
  std::printf("  z_max, z_com, z_min, r_max: sphere centres (m); wall r = %.3f m, disc r = %.3f m, sphere r = %.4f m\n",
              kWallRadius, kDiscRadius, kRadius);

  bool all_ok = true;
  for (const Result& r : results) all_ok = all_ok && r.ok;
  return all_ok ? 0 : 1;
}
