// Reproducibility: the same scene gives bit-identical results for the same thread count (and,
// as the force loops write only what their index owns, for different thread counts too);
// the tangential history of a contact survives neighbour-list rebuilds, and the skin (how often
// the list is rebuilt, how its rows are laid out) does not change the result.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <map>
#include <set>
#include <vector>

#include "virtual_finishing/dem/parallel.hpp"
#include "virtual_finishing/dem/row_split.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/dem/simulation.hpp"

using namespace vf::dem;

namespace {

constexpr double kRadius = 0.005;
constexpr double kDensity = 2520.0;

struct State {
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<Quat> orientation;
  int contacts = 0;
  int rebuilds = 0;
  int wall_contacts = 0;
  int moved_in_memory = 0;    // bodies whose index is not their id
  int joined_at_index = -1;   // index of the body that joined the run (BoxOptions::join_at_step)
  StepTimes times;            // the engine's own account of the steps, part by part
  double loop_seconds = 0.0;  // s, wall clock of the steps, timed around the loop
};

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}
bool same_bits(const std::vector<Quat>& a, const std::vector<Quat>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Quat)) == 0;
}

// A vertical wall of the box through `centre`, facing `inward`.
TriangleMesh side_wall(const std::string& name, const Vec3& centre, const Vec3& inward, double half, double height) {
  const Vec3 u = Vec3::UnitZ().cross(inward);  // (z x n) x z = n: front side faces inward
  std::vector<Vec3> p = {centre - half * u, centre + half * u, centre + half * u + height * Vec3::UnitZ(),
                         centre - half * u + height * Vec3::UnitZ()};
  return make_mesh(name, p, {{0, 1, 2}, {0, 2, 3}});
}

// 1100 spheres (10 x 10 x 11, random offsets and velocities) rain into a 110 mm box with a
// polyurethane floor and walls (SPEC 4 parameters); `steps` steps with `threads` OpenMP threads.
constexpr int kLayers = 11, kPerRow = 10;
constexpr int kSpheres = kLayers * kPerRow * kPerRow;
// Enough spheres that the engine's loops really run in parallel.
static_assert(kSpheres >= kMinParallelItems, "the scene must be large enough for the parallel loops");

struct BoxOptions {
  bool sphere_orientation = false;
  int resort_steps = 500;  // the bodies trade places in memory every 500 steps (0: never)
  // Before this step a sphere joins the run (-1: none), low beside the box, so that the re-sort
  // moves it in among the others: outside the walls' reach, it falls without touching anything.
  int join_at_step = -1;
};

State run_box(int threads, int steps, const BoxOptions& box = {}) {
  MaterialTable t;
  const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
  const int pu = t.add({"polyurethane", 1250, 0.1e9, 0.45});
  t.set_pair(c, c, {0.41, 0.72, 0.0, 0.0});
  t.set_pair(c, pu, {0.93, 0.76, 0.0, 0.0});
  t.set_pair(pu, pu, {0.9, 0.7, 0.0, 0.0});
  Settings s;
  s.threads = threads;
  s.sphere_orientation = box.sphere_orientation;
  s.resort_steps = box.resort_steps;
  Simulation sim(t, s);
  std::mt19937 rng(12345u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double half = 0.055, pitch = 0.0106;
  for (int k = 0; k < kLayers; ++k)
    for (int j = 0; j < kPerRow; ++j)
      for (int i = 0; i < kPerRow; ++i) {
        const double x = -half + pitch * (i + 0.7) + 0.0002 * u(rng);
        const double y = -half + pitch * (j + 0.7) + 0.0002 * u(rng);
        BodySpec b = solid_sphere(kRadius, kDensity, c, Vec3(x, y, 0.0056 + pitch * k));
        const double vx = 0.5 * u(rng), vy = 0.5 * u(rng), vz = -0.5 + 0.5 * u(rng);
        b.velocity = Vec3(vx, vy, vz);
        sim.add_body(b);
      }
  sim.add_wall(make_plate("floor", half, half, 0.0, 22, 22), pu);
  for (const Vec3& n : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)})
    sim.add_wall(side_wall("side", -half * n, n, half, 0.2), pu);
  sim.initialize();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    if (i == box.join_at_step) sim.add_body(solid_sphere(kRadius, kDensity, c, Vec3(0.085, 0.0, 0.006)));
    sim.step();
  }
  const double loop_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Only a comparison of thread counts if OpenMP really gave the engine a team of this size.
  int team = 0;
#pragma omp parallel
#pragma omp single
  team = omp_get_num_threads();
  EXPECT_EQ(team, threads) << "OpenMP gave the run " << team << " threads";
  State st;
  for (int id = 0; id < sim.bodies().size(); ++id) {  // by id: the bodies were re-sorted in memory
    const int b = sim.body_index(id);
    st.position.push_back(sim.bodies().position[b]);
    st.velocity.push_back(sim.bodies().velocity[b]);
    st.angular_velocity.push_back(sim.bodies().angular_velocity[b]);
    st.orientation.push_back(sim.bodies().orientation[b]);
    st.moved_in_memory += b != id;
  }
  if (box.join_at_step >= 0) st.joined_at_index = sim.body_index(kSpheres);
  st.contacts = sim.sphere_contact_count();
  st.rebuilds = sim.neighbors().rebuild_count();
  for (int sp = 0; sp < sim.spheres().size(); ++sp) st.wall_contacts += sim.wall_contact_count(sp);
  st.times = sim.step_times();
  st.loop_seconds = loop_seconds;
  return st;
}

void expect_identical(const State& a, const State& b) {
  EXPECT_TRUE(same_bits(a.position, b.position));
  EXPECT_TRUE(same_bits(a.velocity, b.velocity));
  EXPECT_TRUE(same_bits(a.angular_velocity, b.angular_velocity));
  EXPECT_TRUE(same_bits(a.orientation, b.orientation));
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(a.wall_contacts, b.wall_contacts);
}

// The largest differences between two runs' bodies, by id (m, m/s).
std::pair<double, double> largest_differences(const State& a, const State& b) {
  double position = 0.0, velocity = 0.0;
  for (std::size_t id = 0; id < std::min(a.position.size(), b.position.size()); ++id) {
    position = std::max(position, (a.position[id] - b.position[id]).norm());
    velocity = std::max(velocity, (a.velocity[id] - b.velocity[id]).norm());
  }
  return {position, velocity};
}

constexpr int kSteps = 2000;  // 26 ms: spheres collide in flight and the lowest layer lands

// The reference run with 2 threads, shared by the tests below.
const State& reference() {
  static const State st = run_box(2, kSteps);
  return st;
}

TEST(Determinism, SameThreadCountGivesBitIdenticalResults) {
  const State& a = reference();
  ASSERT_EQ(static_cast<int>(a.position.size()), kSpheres);
  // The scene is not trivial: many sphere-sphere and wall contacts, list rebuilds.
  EXPECT_GT(a.contacts, 100);
  EXPECT_GT(a.wall_contacts, 50);
  EXPECT_GT(a.rebuilds, 3);
  expect_identical(a, run_box(2, kSteps));
}

// The benchmark's breakdown (bench/compare_liggghts.py): the parts cover the steps and nothing
// else - not the set-up's own neighbour list - and each part that the scene exercises is booked.
TEST(Determinism, StepTimesAccountForTheStepsPartByPart) {
  const State& a = reference();
  const StepTimes& t = a.times;
  EXPECT_EQ(t.steps, kSteps);
  EXPECT_GT(t.pair, 0.0);
  EXPECT_GT(t.neighbor, 0.0);
  EXPECT_GT(t.wall, 0.0);
  EXPECT_GT(t.other, 0.0);
  EXPECT_LE(t.total(), a.loop_seconds);
  EXPECT_GE(t.total(), 0.9 * a.loop_seconds) << "parts of the step were left out";
}

TEST(Determinism, OneAndTwoThreadsGiveBitIdenticalResults) {
  expect_identical(run_box(1, kSteps), reference());
}

// Three threads cut the rows at other places than two: still the same result.
TEST(Determinism, ThreeThreadsGiveBitIdenticalResults) {
  expect_identical(run_box(3, kSteps), reference());
}

// Re-sorting the bodies in memory renumbers them, their spheres, their pairs and their wall
// contacts; each body keeps its id, and each contact its history: the run agrees with one that
// never re-sorts to round-off (the sums of a sphere's forces run in another order), where a pair
// whose members changed order and kept its spring the wrong way round, or a wall contact left
// behind, moves bodies by micrometres within a few steps.
TEST(Determinism, ResortedBodiesKeepTheirIdsAndTheirContactsHistory) {
  const int steps = 1050;  // re-sorted at steps 500 and 1000, when most spheres touch
  BoxOptions never;
  never.resort_steps = 0;
  const State kept = run_box(2, steps, never);
  const State resorted = run_box(2, steps);
  EXPECT_EQ(kept.moved_in_memory, 0);
  EXPECT_GT(resorted.moved_in_memory, kSpheres / 2);
  EXPECT_EQ(resorted.contacts, kept.contacts);
  EXPECT_EQ(resorted.wall_contacts, kept.wall_contacts);
  EXPECT_GT(kept.contacts, 50);
  EXPECT_GT(kept.wall_contacts, 50);
  const auto [worst_position, worst_velocity] = largest_differences(resorted, kept);
  EXPECT_LT(worst_position, 1e-12);  // m
  EXPECT_LT(worst_velocity, 1e-9);   // m/s
  std::printf("re-sorted against kept: %d bodies moved in memory, largest differences %.3g m, %.3g m/s\n",
              resorted.moved_in_memory, worst_position, worst_velocity);
}

// A body that joins the run (a layer of a pour, a workpiece dropped in) waits for the next step's
// neighbour list; when that step re-sorts, the pairs of the spheres already there still keep
// their history under their new numbers. It used to be handed to the pairs that took over the
// old numbers.
TEST(Determinism, ABodyJoiningJustBeforeAResortLeavesEveryContactItsHistory) {
  const int steps = 550;
  BoxOptions never, resort;
  never.join_at_step = resort.join_at_step = 499;  // step 499 re-sorts
  never.resort_steps = 0;
  const State kept = run_box(2, steps, never);
  const State resorted = run_box(2, steps, resort);
  ASSERT_EQ(static_cast<int>(resorted.position.size()), kSpheres + 1);
  EXPECT_GT(resorted.moved_in_memory, kSpheres / 2);
  EXPECT_LT(resorted.joined_at_index, kSpheres / 2) << "the joined sphere stayed at the end";
  EXPECT_GT(kept.contacts, 50);
  EXPECT_EQ(resorted.contacts, kept.contacts);
  EXPECT_EQ(resorted.wall_contacts, kept.wall_contacts);
  const auto [worst_position, worst_velocity] = largest_differences(resorted, kept);
  EXPECT_LT(worst_position, 1e-12);  // m
  EXPECT_LT(worst_velocity, 1e-9);   // m/s
  std::printf("joined and re-sorted against kept: %d contacts, largest differences %.3g m, %.3g m/s\n", kept.contacts,
              worst_position, worst_velocity);
}

// A centred sphere's orientation acts on nothing: turning it (dem.sphere_orientation) changes
// no position, velocity or contact to the bit; left off, every sphere keeps the orientation it
// was added with, while turned ones have really turned.
TEST(Determinism, TurningTheSpheresChangesNothingButTheirOrientation) {
  const State& still = reference();
  BoxOptions turning;
  turning.sphere_orientation = true;
  const State turned = run_box(2, kSteps, turning);
  EXPECT_TRUE(same_bits(still.position, turned.position));
  EXPECT_TRUE(same_bits(still.velocity, turned.velocity));
  EXPECT_TRUE(same_bits(still.angular_velocity, turned.angular_velocity));
  EXPECT_EQ(still.contacts, turned.contacts);
  EXPECT_EQ(still.wall_contacts, turned.wall_contacts);
  int kept = 0, moved = 0;
  for (std::size_t b = 0; b < still.orientation.size(); ++b) {
    if (still.orientation[b].coeffs() == Quat::Identity().coeffs()) ++kept;
    if (turned.orientation[b].angularDistance(Quat::Identity()) > 1e-3) ++moved;
  }
  EXPECT_EQ(kept, kSpheres);
  EXPECT_GT(moved, kSpheres / 2);
}

// The force loops give each thread a contiguous range of rows cut by work, not by count: a dense
// tenth of the rows carrying most pairs must not all go to one thread.
TEST(Determinism, RowSplitBalancesTheWorkInContiguousRanges) {
  const int n = 1000;
  auto weight = [](int r) { return r < 100 ? 50.0 : 1.0; };  // total 5,900
  for (int parts : {2, 3, 5}) {
    RowSplit split;
    split.balance(n, parts, weight);
    int next = 0;
    for (int t = 0; t < parts; ++t) {
      const auto [r0, r1] = split.range(t, parts, n);
      EXPECT_EQ(r0, next) << parts << " parts: the ranges follow each other";
      double work = 0.0;
      for (int r = r0; r < r1; ++r) work += weight(r);
      EXPECT_NEAR(work, 5900.0 / parts, 50.0) << parts << " parts, thread " << t;
      next = r1;
    }
    EXPECT_EQ(next, n) << parts << " parts cover every row";
  }
  // A team the split was not cut for, or other rows, get an even split; one thread takes all.
  RowSplit split;
  split.balance(n, 2, weight);
  EXPECT_EQ(split.range(0, 2, n).second, 59);
  EXPECT_EQ(split.range(1, 4, n), std::make_pair(250, 500));
  EXPECT_EQ(split.range(0, 2, 800), std::make_pair(0, 400));
  EXPECT_EQ(split.range(0, 1, n), std::make_pair(0, n));
}

// The next cut follows the threads' clocks: when the first range took three times the time per
// weight of the second, the new ranges take equal time at those rates. Clocks that do not cover
// the rows cut (another team, other rows, a thread without time) leave the cut to the weights,
// and a thread the system paused does not lose all its rows.
TEST(Determinism, RowSplitFollowsTheThreadsBusyTimes) {
  const int n = 1000;
  auto uniform = [](int) { return 1.0; };
  auto time_of = [](int r0, int r1) {  // rows below 500 cost 3 ms each, the others 1 ms
    double t = 0.0;
    for (int r = r0; r < r1; ++r) t += r < 500 ? 3e-3 : 1e-3;
    return t;
  };
  RowSplit split;
  split.balance(n, 2, uniform);
  ASSERT_EQ(split.range(0, 2, n), std::make_pair(0, 500));
  split.add_busy(0, time_of(0, 500));
  split.add_busy(1, time_of(500, n));
  split.balance(n, 2, uniform);
  const auto [a0, a1] = split.range(0, 2, n);
  const auto [b0, b1] = split.range(1, 2, n);
  EXPECT_EQ(a1, b0);
  EXPECT_NEAR(time_of(a0, a1), time_of(b0, b1), 6e-3) << "cut at row " << a1;
  // No time since the cut: the weights alone, rows [0, 500) again.
  split.balance(n, 2, uniform);
  EXPECT_EQ(split.range(0, 2, n).second, 500);

  // Time from a run over other rows, or from one thread only, is not used.
  split.add_busy(0, 3.0);
  split.add_busy(1, 1.0);
  split.balance(n + 1, 2, uniform);
  EXPECT_EQ(split.range(0, 2, n + 1).second, 501);
  split.add_busy(0, 3.0);
  split.balance(n + 1, 2, uniform);
  EXPECT_EQ(split.range(0, 2, n + 1).second, 501);
  // A range that took a hundred times as long (a paused thread) keeps a third of the rows.
  split.balance(n, 2, uniform);
  split.add_busy(0, 100.0);
  split.add_busy(1, 1.0);
  split.balance(n, 2, uniform);
  EXPECT_GT(split.range(0, 2, n).second, 300);
  EXPECT_LT(split.range(0, 2, n).second, 500);
}

// Records the contact of the watched body at every step.
struct ContactLog : ContactObserver {
  std::vector<ContactState> steps;
  int missing = 0;
  void on_step(double, const std::vector<ContactState>& active) override {
    if (active.empty()) ++missing;
    else steps.push_back(active.front());
  }
};

// Ceramic media (SPEC 4) alone; *c is its material.
MaterialTable ceramic(int* c) {
  MaterialTable t;
  *c = t.add({"ceramic", kDensity, 77e9, 0.19});
  t.set_pair(*c, *c, {0.41, 0.72, 0.0, 0.0});
  return t;
}

// No gravity, 2 threads, the given skin (fraction of a diameter).
Settings weightless(double skin) {
  Settings s;
  s.threads = 2;
  s.gravity = Vec3::Zero();
  s.skin = skin;
  s.resort_steps = 500;
  return s;
}

TEST(Determinism, TangentialHistorySurvivesNeighbourListRebuilds) {
  // A heavy, non-rotating sphere B slides slowly round a fixed sphere A at constant overlap
  // (held by a distance constraint about A's centre). With a skin of 1 % of a diameter the
  // neighbour list is rebuilt every ~100 steps, while the tangential spring needs ~8 steps to
  // reach the Coulomb limit: if a rebuild lost the history, F_t would drop far below mu F_n.
  int c = 0;
  const MaterialTable t = ceramic(&c);
  Settings s = weightless(0.01);
  s.timestep = 5e-5;
  Simulation sim(t, s);
  BodySpec a = solid_sphere(kRadius, kDensity, c, Vec3::Zero());
  a.fixed = true;
  const double overlap = 1e-5;
  const double L = 2.0 * kRadius - overlap;
  BodySpec b = solid_sphere(kRadius, kDensity, c, Vec3(L, 0, 0));
  b.mass = 1000.0;                          // kg: friction barely slows it
  b.inertia = Vec3::Constant(1000.0);       // kg m^2: and hardly turns it
  const double speed = 0.01;                // m/s, 0.5 um per step
  b.velocity = Vec3(0, speed, 0);
  sim.add_body(a);
  const int ib = sim.add_body(b);
  sim.add_constraint({ib, Vec3::Zero(), L});
  ContactLog log;
  sim.add_observer(&log);
  sim.watch_body(ib);
  sim.initialize();
  const int rebuilds0 = sim.neighbors().rebuild_count();
  const int n_steps = 3000;
  for (int i = 0; i < n_steps; ++i) {
    // A body joining the run renumbers nothing: the contact keeps its spring (a join used to
    // drop every contact's history).
    if (i == n_steps / 2) {
      BodySpec far = b;  // as heavy as B, so the timestep stays
      far.position = Vec3(0.5, 0.5, 0.5);
      sim.add_body(far);
    }
    sim.step();
  }
  EXPECT_EQ(log.missing, 0);
  ASSERT_EQ(static_cast<int>(log.steps.size()), n_steps);
  EXPECT_GE(sim.neighbors().rebuild_count() - rebuilds0, 20);
  const double k_n = 0.5 * 1e-3 * 77e9 * 2 * kRadius;
  for (int i = 50; i < n_steps; ++i) {
    const ContactState& cs = log.steps[i];
    ASSERT_NEAR(cs.normal_force / (k_n * overlap), 1.0, 1e-3) << "step " << i;
    // Sliding: F_t stays at the Coulomb limit, opposing the motion, at every step.
    ASSERT_NEAR(cs.tangential_force.norm() / (0.41 * cs.normal_force), 1.0, 1e-6) << "step " << i;
    ASSERT_LT(cs.tangential_force.normalized().dot(cs.slip_velocity.normalized()), -0.999) << "step " << i;
    // One contact all along: it started at the first step.
    ASSERT_EQ(cs.start_time, log.steps[0].start_time) << "step " << i;
  }
  // It slid 1.5 mm round A (0.15 rad).
  EXPECT_NEAR(sim.bodies().position[ib].y(), speed * n_steps * 5e-5, 0.05 * speed * n_steps * 5e-5);
}

// 1100 spheres thrown together in free space (no walls): a dense, churning cluster. With a
// skin of 2 % of a diameter the list is rebuilt every few steps and the spheres change rows as
// the grid order changes; with a skin of 100 % hardly ever. Each sphere's forces are summed in
// partner order and the reactions in first-member order whatever the list holds, and the
// bodies are re-sorted in memory at the same steps by the same grid, so the two runs agree to
// the bit, unless a rebuild loses or misplaces a contact's history.
// 1100 spheres at the corners of a 10 x 10 x 11 lattice, all moving inwards and spinning.
void add_cluster(Simulation& sim, int material) {
  static_assert(1100 >= kMinParallelItems, "the cluster must be large enough to be re-sorted");
  std::mt19937 rng(777u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 11; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const Vec3 p = 0.0115 * (Vec3(i, j, k) - Vec3(4.5, 4.5, 5.0)) + 0.0003 * Vec3(u(rng), u(rng), u(rng));
        BodySpec b = solid_sphere(kRadius, kDensity, material, p);
        b.velocity = -10.0 * p + 0.02 * Vec3(u(rng), u(rng), u(rng));  // m/s: inwards, 0.5 m/s at the edge
        b.angular_velocity = 50.0 * Vec3(u(rng), u(rng), u(rng));
        sim.add_body(b);
      }
}

// The positions by index; `memory_order` gets each id's index.
std::vector<Vec3> run_cluster(double skin, int* rebuilds, std::vector<int>* memory_order) {
  int c = 0;
  const MaterialTable t = ceramic(&c);
  const Settings s = weightless(skin);
  Simulation sim(t, s);
  add_cluster(sim, c);
  sim.initialize();
  const int rebuilds0 = sim.neighbors().rebuild_count();
  int most_contacts = 0;
  for (int i = 0; i < 3000; ++i) {
    sim.step();
    most_contacts = std::max(most_contacts, sim.sphere_contact_count());
  }
  *rebuilds = sim.neighbors().rebuild_count() - rebuilds0;
  EXPECT_GT(most_contacts, 1100);  // dense: more than one contact per sphere at its densest
  int moved = 0;
  for (int id = 0; id < sim.bodies().size(); ++id) {
    memory_order->push_back(sim.body_index(id));
    moved += sim.body_index(id) != id;
  }
  EXPECT_GT(moved, 100);  // re-sorted in memory
  return sim.bodies().position;
}

TEST(Determinism, TheSkinDoesNotChangeTheResult) {
  int rebuilds_small = 0, rebuilds_large = 0;
  std::vector<int> order_small, order_large;
  const std::vector<Vec3> small = run_cluster(0.02, &rebuilds_small, &order_small);
  const std::vector<Vec3> large = run_cluster(1.0, &rebuilds_large, &order_large);
  EXPECT_EQ(order_small, order_large);
  EXPECT_GT(rebuilds_small, 10 * std::max(1, rebuilds_large));
  EXPECT_TRUE(same_bits(small, large));
}

}  // namespace

// Observers hear of exactly the pair contacts of watched bodies: every step, each touching pair
// with a watched member once (counted here from the positions), and when a pair stops
// touching, its record once. In the churning cluster on 2 threads with a small skin (rows
// change at every rebuild), every third body watched.
class PairAudit : public ContactObserver {
 public:
  explicit PairAudit(const Simulation& sim) : sim_(sim) {}
  void on_step(double, const std::vector<ContactState>& active) override {
    std::set<std::pair<int, int>> now;
    for (const ContactState& c : active) {
      ASSERT_GE(c.sphere_b, 0) << "a wall contact in a scene without walls";
      EXPECT_TRUE(now.insert(key(c.sphere_a, c.sphere_b)).second) << "a pair told twice";
    }
    EXPECT_EQ(now, touching_pairs());
    for (const auto& p : previous_)
      if (!now.count(p)) ++expected_ended_[p];
    previous_ = now;
  }
  void on_contact_ended(const ContactRecord& r) override { ++ended_[key(r.last.sphere_a, r.last.sphere_b)]; }
  // How often each pair's contact ended so far: (told, seen here).
  using Ends = std::map<std::pair<int, int>, int>;
  std::pair<Ends, Ends> ends() const { return {ended_, expected_ended_}; }
  std::size_t most_active = 0;

 private:
  // By the bodies' ids (each body is one sphere): the unwatched ones are re-sorted in memory.
  std::pair<int, int> key(int sphere_a, int sphere_b) const {
    const int a = sim_.body_id(sim_.spheres().body[sphere_a]), b = sim_.body_id(sim_.spheres().body[sphere_b]);
    return {std::min(a, b), std::max(a, b)};
  }
  std::set<std::pair<int, int>> touching_pairs() {
    std::set<std::pair<int, int>> out;
    const SphereStore& sp = sim_.spheres();
    for (int i = 0; i < sp.size(); ++i) {
      if (sp.body[i] % 3 != 0) continue;
      for (int j = 0; j < sp.size(); ++j) {
        if (j == i || sp.body[j] == sp.body[i]) continue;
        const double reach = sp.radius[i] + sp.radius[j];
        if ((sp.position[i] - sp.position[j]).squaredNorm() < reach * reach) out.insert(key(i, j));
      }
    }
    most_active = std::max(most_active, out.size());
    return out;
  }
  const Simulation& sim_;
  std::set<std::pair<int, int>> previous_;
  Ends expected_ended_, ended_;
};

TEST(Determinism, ObserversHearOfEveryWatchedPairOnce) {
  int c = 0;
  const MaterialTable t = ceramic(&c);
  Simulation sim(t, weightless(0.02));
  add_cluster(sim, c);
  for (int b = 0; b < sim.bodies().size(); b += 3) sim.watch_body(b);
  PairAudit audit(sim);
  sim.add_observer(&audit);
  sim.initialize();
  // The cluster collapses (contacts start) and rebounds (they end) within 1500 steps. The observers
  // read the touching flags by reverse slot: they must follow every start and end, across rebuilds.
  long mismatched = 0, touching = 0;
  for (int i = 0; i < 1500 && !HasFailure(); ++i) {
    sim.step();
    const NeighborList& list = sim.neighbors();
    for (int k = 0; k < list.pairs(); ++k) {
      touching += list.touching(k);
      mismatched += list.touching_at_slot(list.reverse_slot(k)) != list.touching(k);
    }
  }
  EXPECT_EQ(mismatched, 0);
  EXPECT_GT(touching, 100000);
  const auto [told, expected] = audit.ends();
  EXPECT_GT(audit.most_active, 300u);
  EXPECT_GT(expected.size(), 300u);
  EXPECT_EQ(told, expected);
}

// The list holds exactly the pairs a brute-force search finds (i < j of different bodies, not
// both fixed, closer than r_i + r_j + skin), in a dense pack of two sizes and with one sphere
// far away (which coarsens the grid).
TEST(Determinism, NeighbourListHoldsExactlyThePairsWithinTheCutoff) {
  for (const bool far_sphere : {false, true}) {
    int c = 0;
    Simulation sim(ceramic(&c), Settings{});
    std::mt19937 rng(7u);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 1500; ++k) {
      const Vec3 at(0.1 * u(rng), 0.1 * u(rng), 0.05 * u(rng));
      BodySpec b = solid_sphere(k % 3 == 0 ? 0.006 : 0.003, kDensity, c, at);
      b.fixed = k % 7 == 0;
      sim.add_body(b);
    }
    if (far_sphere) sim.add_body(solid_sphere(0.003, kDensity, c, Vec3(5.0, 5.0, 5.0)));
    sim.initialize();
    const NeighborList& list = sim.neighbors();
    const SphereStore& sp = sim.spheres();
    const std::vector<Vec3>& at = list.built_at();
    std::set<std::pair<int, int>> listed, expected;
    for (int r = 0; r < list.rows(); ++r)
      for (int k = list.row_start(r); k < list.row_start(r + 1); ++k)
        listed.emplace(list.spatial_order()[r], list.partner(k));
    for (int i = 0; i < sp.size(); ++i)
      for (int j = i + 1; j < sp.size(); ++j) {
        const double cut = sp.radius[i] + sp.radius[j] + list.skin();
        if (sim.bodies().is_fixed(sp.body[i]) && sim.bodies().is_fixed(sp.body[j])) continue;
        if ((at[j] - at[i]).squaredNorm() < cut * cut) expected.emplace(i, j);
      }
    EXPECT_GT(expected.size(), 3000u);
    EXPECT_EQ(listed.size(), static_cast<std::size_t>(list.pairs())) << "no pair twice";
    EXPECT_TRUE(listed == expected) << (far_sphere ? "with" : "without") << " a far sphere: " << listed.size()
                                    << " listed, " << expected.size() << " expected";
  }
}
