// The force loops: sphere-sphere pairs from the neighbour list, sphere-wall contacts from
// the wall grids, and the gathering onto spheres and bodies. Each loop writes only what its
// own index owns, so the result does not depend on the thread schedule (no atomics). The
// loops over spheres visit them in the neighbour list's spatial order: consecutive spheres are
// neighbours, so their partners' data and the wall triangles they touch are still in cache
// (the result does not depend on the order either). Each thread takes one contiguous range of
// rows, cut by work at every rebuild and fed by each thread's busy time (RowSplit): the pair loop, the gather and the record copy
// share one split, so each core reads in the gather and the next step what it wrote itself
// (chunks handed out dynamically passed lines between the cores and cost a fifth of the
// two-thread rate, measured: bench/run_bench.sh, N = 17,000); the wall loop has its own split by
// wall triangles, so the rows' records it reads near a cut may have been written by the other core.
#include <algorithm>
#include <cmath>

#include <omp.h>

#include "virtual_finishing/dem/parallel.hpp"
#include "virtual_finishing/dem/simulation.hpp"

namespace vf::dem {

namespace {

// Velocity of the material point p of a body moving at v and turning at w about its centre.
inline Vec3 point_velocity(const Vec3& v, const Vec3& w, const Vec3& centre, const Vec3& p) {
  return v + cross(w, p - centre);
}

inline Vec3 point_velocity(const BodyStore& b, int body, const Vec3& p) {
  return point_velocity(b.velocity[body], b.angular_velocity[body], b.position[body], p);
}

// How many pairs ahead the force loop prefetches.
constexpr int kPrefetchPairs = 4;

// Work of F_n over the overlap change ds (trapezoid), split into loading and total.
inline void add_work(double fn_old, double fn_new, double ds, double& loading, double& total) {
  const double w = 0.5 * (fn_old + fn_new) * ds;
  total += w;
  if (ds > 0.0) loading += w;
}

// Friction work of one step: |F_t| times the slip speed over dt (while the contact slips F_t
// opposes the slip, so this is the energy friction takes; while it sticks the slip is small).
inline double sliding_work(const Vec3& tangential_force, const Vec3& slip_velocity, double dt) {
  return std::sqrt(tangential_force.squaredNorm() * slip_velocity.squaredNorm()) * dt;
}

}  // namespace

Vec3 Simulation::rolling_torque(int a, int material_b, const Vec3& n, const Vec3& w_a, const Vec3& w_b,
                                double inv_inertia_b, double r_a, double r_b, double normal_force) const {
  const double mu_r = materials_.pair(spheres_.material[a], material_b).rolling_friction;
  const double r_eff = r_b > 0.0 ? r_a * r_b / (r_a + r_b) : r_a;
  const double inv_inertia = bodies_.inv_inertia[spheres_.body[a]].maxCoeff() + inv_inertia_b;
  return RollingResistance::torque(mu_r, r_eff, normal_force, n, w_a - w_b, inv_inertia, dt_);
}

bool Simulation::watched_wall_contact(int s, int wall) const {
  const int surface_of = walls_[wall].body;
  return body_watched_[spheres_.body[s]] || walls_[wall].watched || (surface_of >= 0 && body_watched_[surface_of]);
}

void Simulation::compute_forces() {
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const int b = walls_[w].body;
    wall_poses_[w] = b < 0 ? WallPose::of_motion(walls_[w].motion, time_)
                           : WallPose::of_body(bodies_.position[b], bodies_.orientation[b], bodies_.velocity[b],
                                               bodies_.angular_velocity[b]);
  }
  worst_overlap_ratio_ = 0.0;
  step_clock_.lap(step_times_.other);
  sphere_sphere_forces();
  step_clock_.lap(step_times_.pair);
  sphere_wall_forces();
  step_clock_.lap(step_times_.wall);
  gather_body_forces();
  add_fluid_forces();
  add_surface_reactions();
}

ContactState Simulation::pair_state(int k) const {
  const PairHistory& h = neighbors_.history(k);
  const PairObservation& o = neighbors_.observation(k);
  const int a = neighbors_.first_of(k), b = neighbors_.partner(k);
  ContactState c;
  c.body_a = spheres_.body[a];
  c.sphere_a = a;
  c.body_b = spheres_.body[b];
  c.sphere_b = b;
  const Vec3 d = spheres_.position[a] - spheres_.position[b];
  c.normal = d.normalized();
  c.overlap = h.overlap;
  c.point = spheres_.position[a] - c.normal * (spheres_.radius[a] - 0.5 * h.overlap);
  c.normal_force = h.normal_force;
  // F_t = -k_t s_t holds before and after truncation, and does not depend on per-pair force
  // arrays that a neighbour-list rebuild has renumbered.
  c.tangential_force = -h.coefficients.k_n * h.spring;
  const Vec3 v = point_velocity(bodies_, c.body_a, c.point) - point_velocity(bodies_, c.body_b, c.point);
  c.overlap_rate = -v.dot(c.normal);
  c.slip_velocity = v + c.overlap_rate * c.normal;
  c.start_time = o.start_time;
  c.work_loading = o.work_loading;
  c.work_total = o.work_total;
  c.work_sliding = o.work_sliding;
  c.peak_normal_force = o.peak_force;
  return c;
}

ContactState Simulation::wall_state(int s, const WallContact& w) const {
  ContactState c;
  c.body_a = spheres_.body[s];
  c.sphere_a = s;
  c.body_b = walls_[w.mesh].body;
  c.mesh = w.mesh;
  c.triangle = w.triangle;
  c.point = w.point;
  c.normal = w.normal;
  c.overlap = w.overlap;
  c.overlap_rate = w.overlap_rate;
  c.normal_force = w.normal_force;
  c.tangential_force = w.force - w.normal_force * w.normal;
  c.slip_velocity = w.slip_velocity;
  c.start_time = w.start_time;
  c.work_loading = w.work_loading;
  c.work_total = w.work_total;
  c.work_sliding = w.work_sliding;
  c.peak_normal_force = w.peak_force;
  return c;
}

void Simulation::copy_sphere_motion() {
  const int n = spheres_.size();
  const int* order = neighbors_.spatial_order();
  motion_.resize(n);
  // By the pair loop's rows: each thread writes the records it reads first.
#pragma omp parallel if (n >= kMinParallelItems)
  {
    const auto [r0, r1] = pair_split_.range(omp_get_thread_num(), omp_get_num_threads(), n);
    for (int r = r0; r < r1; ++r) fill_motion(motion_[r], order[r]);
  }
}

void Simulation::sphere_sphere_forces() {
  const int n = spheres_.size();
  // kick_drift_place wrote the records as it moved the bodies, unless the rows or the
  // positions changed since.
  if (!motion_current_) copy_sphere_motion();
  motion_current_ = false;
  const int n_pairs = neighbors_.pairs();
  const int zero_reaction = n_pairs;  // pair_reaction_'s last element (rebuild_neighbors)
  row_force_.resize(n);
  row_torque_.resize(n);
  ended_by_thread_.resize(std::max<std::size_t>(ended_by_thread_.size(), omp_get_max_threads()));
  for (auto& ended : ended_by_thread_) ended.clear();
  const double dt = dt_;
  const double t = time_;
  double worst = 0.0;
#pragma omp parallel reduction(max : worst) if (n >= kMinParallelItems)
  {
    const auto [r0, r1] = pair_split_.range(omp_get_thread_num(), omp_get_num_threads(), n);
    const double busy_from = omp_get_wtime();  // the thread's busy time feeds the next cut
    // This thread's reactions, one after the other from its first pair's index on (it has no
    // more touching pairs than pairs): written densely, not one scattered line per pair.
    int reaction = neighbors_.row_start(r0);
    for (int idx = r0; idx < r1; ++idx) {
      const SphereMotion& mi = motion_[idx];
      const int i = mi.sphere;
      const Vec3 pi = mi.position;
      const double ri = mi.radius;
      // The forces of the pairs where i is first are summed here, in pair order; those where it
      // is second are added by the gather below.
      Vec3 f_i = Vec3::Zero(), tq_i = Vec3::Zero();
      for (int k = neighbors_.row_start(idx); k < neighbors_.row_start(idx + 1); ++k) {
        // The partner's record and the pair's history are the loop's cache misses: ask for
        // those of a pair a few ahead while this one is computed.
        if (k + kPrefetchPairs < n_pairs) {
          const char* ahead = reinterpret_cast<const char*>(&motion_[neighbors_.partner_row(k + kPrefetchPairs)]);
          for (std::size_t line = 0; line < sizeof(SphereMotion); line += 64) __builtin_prefetch(ahead + line);
          __builtin_prefetch(&neighbors_.history(k + kPrefetchPairs));
        }
        const SphereMotion& mj = motion_[neighbors_.partner_row(k)];
        const bool watched = watching_ && (mi.watched || mj.watched);
        const Vec3 d = pi - mj.position;
        const double reach = ri + mj.radius;
        const double dist2 = d.squaredNorm();
        if (dist2 >= reach * reach) {
          if (neighbors_.touching(k)) {
            if (watched) {
              ContactRecord rec{pair_state(k), t};
              rec.last.overlap = 0.0;
              ended_by_thread_[omp_get_thread_num()].emplace_back(2L * i, rec);
            }
            neighbors_.history(k) = PairHistory();
            reaction_of_slot_[neighbors_.reverse_slot(k)] = zero_reaction;
            // Observations are only ever written for watched pairs: the others stay at the default.
            if (watched) neighbors_.observation(k) = PairObservation();
            neighbors_.set_touching(k, false);
          }
          continue;
        }
        PairHistory& h = neighbors_.history(k);
        const double dist = std::sqrt(dist2);
        const Vec3 nrm = d / dist;
        const double overlap = reach - dist;
        // Measured against the bodies' sizes: a clump's small spheres may sink further than their own size.
        worst = std::max(worst, overlap / std::min(mi.stiffness_length, mj.stiffness_length));
        const Vec3 p = pi - nrm * (ri - 0.5 * overlap);
        const Vec3 v = point_velocity(mi.body_velocity, mi.body_angular_velocity, mi.body_position, p) -
                       point_velocity(mj.body_velocity, mj.body_angular_velocity, mj.body_position, p);
        const double rate = -v.dot(nrm);
        const Vec3 slip = v + rate * nrm;
        if (!neighbors_.touching(k)) {
          neighbors_.set_touching(k, true);
          h.coefficients = pair_coefficients(i, mj.sphere);
          if (wet_friction_) h.coefficients.mu = settings_.fluid.friction_at(h.coefficients.mu, p.z());
        }
        const ContactForce f = LinearSpringDashpot::apply(h.coefficients, overlap, rate, nrm, slip, dt, h.spring);
        if (watched) {
          PairObservation& o = neighbors_.observation(k);
          if (o.start_time < 0.0) o.start_time = t;
          add_work(h.normal_force, f.normal, overlap - h.overlap, o.work_loading, o.work_total);
          o.work_sliding += sliding_work(f.tangential, slip, dt);
          o.peak_force = std::max(o.peak_force, f.normal);
        }
        h.overlap = overlap;
        h.normal_force = f.normal;
        f_i += f.force;
        tq_i += cross(p - mi.body_position, f.force);
        Vec3 tq_j = cross(p - mj.body_position, f.force);
        if (rolling_) {
          const int j = mj.sphere;
          const Vec3 roll =
              rolling_torque(i, spheres_.material[j], nrm, mi.body_angular_velocity, mj.body_angular_velocity,
                             bodies_.inv_inertia[spheres_.body[j]].maxCoeff(), ri, mj.radius, f.normal);
          tq_i += roll;
          tq_j += roll;  // the gather subtracts it: the second body gets -roll
        }
        pair_reaction_[reaction] = {f.force, tq_j};
        reaction_of_slot_[neighbors_.reverse_slot(k)] = reaction++;
      }
      row_force_[idx] = f_i;
      row_torque_[idx] = tq_i;
    }
    pair_split_.add_busy(omp_get_thread_num(), omp_get_wtime() - busy_from);
  }
  worst_overlap_ratio_ = std::max(worst_overlap_ratio_, worst);

  // Gather: -F (and its torque) of the pairs where the sphere is second, in pair order.
  const int* order = neighbors_.spatial_order();
#pragma omp parallel if (n >= kMinParallelItems)
  {
    const auto [r0, r1] = pair_split_.range(omp_get_thread_num(), omp_get_num_threads(), n);
    const double busy_from = omp_get_wtime();
    for (int idx = r0; idx < r1; ++idx) {
      const int q0 = neighbors_.reverse_start(idx), q1 = neighbors_.reverse_start(idx + 1);
      Vec3 f = row_force_[idx], tq = row_torque_[idx];
      // A slot whose pair does not touch names the zero reaction: subtracting it changes nothing,
      // and costs less than a branch on the touching flag, which the CPU cannot predict.
      for (int q = q0; q < q1; ++q) {
        const PairReaction& r = pair_reaction_[reaction_of_slot_[q]];
        f -= r.force;
        tq -= r.torque;
      }
      const int i = order[idx];
      spheres_.force[i] = f;
      spheres_.torque[i] = tq;
    }
    pair_split_.add_busy(omp_get_thread_num(), omp_get_wtime() - busy_from);
  }
}

void Simulation::sphere_wall_forces() {
  if (walls_.empty()) return;
  const int n = spheres_.size();
  const int* order = neighbors_.spatial_order();
  const double dt = dt_;
  const double t = time_;
  const double cos_merge = std::cos(settings_.mesh_merge_angle_deg * kPi / 180.0);
  double worst = 0.0;
#pragma omp parallel reduction(max : worst) if (n >= kMinParallelItems)
  {
    const auto [r0, r1] = wall_split_.range(omp_get_thread_num(), omp_get_num_threads(), n);
    const double busy_from = omp_get_wtime();  // the thread's busy time feeds the next cut
    for (int idx = r0; idx < r1; ++idx) {
      const int s = order[idx];
      const int n_old = wall_count_[s];
      // Far from every wall (most spheres of a bed): nothing to do. Decided before anything
      // else of the sphere is read: the spheres come in spatial order, so each read here is a
      // cache miss.
      if (n_old == 0 && !wall_proximity_.near_wall(s)) continue;
      // The pair loop's record of this step (current since it ran): by row, so read in order,
      // where the sphere's and its body's own arrays would be a cache miss each.
      const SphereMotion& m = motion_[idx];
      const Vec3 c = m.position;
      const double r = m.radius;
      const int b = m.body;
      const double hold_depth = wall_hold_depth(r, m.stiffness_length);
      WallContact* slots = &wall_slots_[static_cast<std::size_t>(s) * kMaxWallContacts];
      WallContact old[kMaxWallContacts];
      std::copy(slots, slots + n_old, old);
      bool old_used[kMaxWallContacts] = {};
      int n_new = 0;
      Vec3 f_sum = Vec3::Zero(), t_sum = Vec3::Zero();
      for (int w = 0; w < static_cast<int>(walls_.size()) && n_new < kMaxWallContacts; ++w) {
        // A body's collision spheres meet machine walls only; nobody touches its own surface, nor
        // that of a body lost from the machine.
        const int wall_body = walls_[w].body;
        if (wall_body == b || (wall_body >= 0 && (spheres_.walls_only[s] || walls_[w].lost))) continue;
        if (wall_body >= 0) {
          const double reach = wall_proximity_.surface_radius(w) + r;
          if ((c - bodies_.position[wall_body]).squaredNorm() >= reach * reach) continue;
        }
        const MeshGrid::Range candidates = wall_proximity_.listed(w)
                                               ? wall_proximity_.triangles(s, w)
                                               : walls_[w].grid.candidates(wall_poses_[w].to_reference(c));
        if (candidates.begin == candidates.end) continue;
        WallHit hits[kMaxWallContacts];
        const HeldContacts held{old, n_old, w, hold_depth};
        const int n_hits =
            find_wall_hits(walls_[w], wall_poses_[w], c, r, cos_merge, candidates, held, hits, kMaxWallContacts - n_new);
        for (int h = 0; h < n_hits; ++h) {
          const WallHit& hit = hits[h];
          // The same surface patch as a contact of the last step keeps that contact's history.
          int match = -1;
          double best = cos_merge;
          for (int o = 0; o < n_old; ++o)
            if (!old_used[o] && old[o].mesh == w && old[o].normal.dot(hit.normal) > best) {
              best = old[o].normal.dot(hit.normal);
              match = o;
            }
          WallContact wc{};
          if (match >= 0) {
            wc = old[match];
            old_used[match] = true;
          } else {
            wc.mesh = w;
            // `WallContact wc{}` zeroes the scalars but not the Eigen vectors (their default
            // constructor leaves them uninitialised); the spring is read before it is written.
            wc.spring.setZero();
            wc.start_time = t;
          }
          const double overlap_old = wc.overlap;
          const double fn_old = wc.normal_force;
          wc.triangle = hit.triangle;
          wc.normal = hit.normal;
          wc.overlap = hit.overlap;
          wc.point = c - hit.normal * (r - 0.5 * hit.overlap);
          worst = std::max(worst, hit.overlap / m.stiffness_length);
          const Vec3 v = point_velocity(m.body_velocity, m.body_angular_velocity, m.body_position, wc.point) -
                         wall_poses_[w].surface_velocity(wc.point);
          wc.overlap_rate = -v.dot(hit.normal);
          wc.slip_velocity = v + wc.overlap_rate * hit.normal;
          ContactCoefficients coefficients = wall_coefficients(s, w);
          if (wet_friction_) coefficients.mu = settings_.fluid.friction_at(coefficients.mu, wc.point.z());
          const ContactForce f = LinearSpringDashpot::apply(coefficients, wc.overlap, wc.overlap_rate, hit.normal,
                                                            wc.slip_velocity, dt, wc.spring);
          add_work(fn_old, f.normal, wc.overlap - overlap_old, wc.work_loading, wc.work_total);
          wc.work_sliding += sliding_work(f.tangential, wc.slip_velocity, dt);
          wc.normal_force = f.normal;
          wc.force = f.force;
          wc.peak_force = std::max(wc.peak_force, f.normal);
          f_sum += f.force;
          t_sum += cross(wc.point - m.body_position, f.force);
          if (rolling_) {
            const Vec3 w_wall = wall_body >= 0 ? bodies_.angular_velocity[wall_body] : wall_poses_[w].omega;
            const double inv_inertia_wall = wall_body >= 0 ? bodies_.inv_inertia[wall_body].maxCoeff() : 0.0;
            wc.rolling_torque = rolling_torque(s, walls_[w].material, hit.normal, m.body_angular_velocity, w_wall,
                                               inv_inertia_wall, r, 0.0, f.normal);
            t_sum += wc.rolling_torque;
          }
          slots[n_new++] = wc;
        }
      }
      if (watching_)
        for (int o = 0; o < n_old; ++o)
          if (!old_used[o] && watched_wall_contact(s, old[o].mesh)) {
            ContactRecord rec{wall_state(s, old[o]), t};
            rec.last.overlap = 0.0;
            ended_by_thread_[omp_get_thread_num()].emplace_back(2L * s + 1, rec);
          }
      wall_count_[s] = n_new;
      if (n_new > 0) {
        spheres_.force[s] += f_sum;
        spheres_.torque[s] += t_sum;
      }
    }
    wall_split_.add_busy(omp_get_thread_num(), omp_get_wtime() - busy_from);
  }
  worst_overlap_ratio_ = std::max(worst_overlap_ratio_, worst);
}

void Simulation::gather_body_forces() {
  const int nb = bodies_.size();
  const Vec3 g = settings_.gravity;
#pragma omp parallel for schedule(static) if (nb >= kMinParallelItems)
  for (int b = 0; b < nb; ++b) {
    Vec3 f = bodies_.mass[b] * g, tq = Vec3::Zero();
    const int s0 = bodies_.first_sphere[b], s1 = s0 + bodies_.sphere_count[b];
    for (int s = s0; s < s1; ++s) {
      f += spheres_.force[s];
      tq += spheres_.torque[s];
    }
    bodies_.force[b] = f;
    bodies_.torque[b] = tq;
  }
}

// The spheres' pushes on the surfaces of free bodies, in sphere order (serial: deterministic).
// Only the spheres marked near a body surface can touch one.
void Simulation::add_surface_reactions() {
  for (int s : wall_proximity_.body_surface_spheres())
    for (int k = 0; k < wall_count_[s]; ++k) {
      const WallContact& c = wall_contact(s, k);
      const int b = walls_[c.mesh].body;
      if (b < 0) continue;
      bodies_.force[b] -= c.force;
      bodies_.torque[b] -= cross(c.point - bodies_.position[b], c.force);
      if (rolling_) bodies_.torque[b] -= c.rolling_torque;
    }
}

void Simulation::notify_observers() {
  if (observers_.empty() || !watching_) return;
  // Pairs: only those of the watched bodies' spheres, found through their rows, told in pair
  // order as a scan of every pair would tell them (a bed has hundreds of thousands of pairs).
  watched_pairs_.clear();
  for (int b : watched_bodies_)
    for (int s = bodies_.first_sphere[b], s1 = s + bodies_.sphere_count[b]; s < s1; ++s) {
      const int r = neighbors_.row_of(s);
      for (int k = neighbors_.row_start(r); k < neighbors_.row_start(r + 1); ++k)
        if (neighbors_.touching(k)) watched_pairs_.push_back(k);
      for (int q = neighbors_.reverse_start(r); q < neighbors_.reverse_start(r + 1); ++q)
        if (neighbors_.touching_at_slot(q)) watched_pairs_.push_back(neighbors_.reverse_pair(q));
    }
  std::sort(watched_pairs_.begin(), watched_pairs_.end());
  watched_pairs_.erase(std::unique(watched_pairs_.begin(), watched_pairs_.end()), watched_pairs_.end());
  active_.clear();
  for (int k : watched_pairs_) active_.push_back(pair_state(k));
  for (int s = 0; s < spheres_.size(); ++s)
    for (int k = 0; k < wall_count_[s]; ++k)
      if (watched_wall_contact(s, wall_contact(s, k).mesh)) active_.push_back(wall_state(s, wall_contact(s, k)));
  for (ContactObserver* o : observers_) o->on_step(time_, active_);
  ended_.clear();
  for (const auto& by_thread : ended_by_thread_) ended_.insert(ended_.end(), by_thread.begin(), by_thread.end());
  // A sphere's key is in one thread's list only, in the order it was found: a stable sort
  // keeps that order.
  std::stable_sort(ended_.begin(), ended_.end(),
                   [](const EndedContact& a, const EndedContact& b) { return a.first < b.first; });
  for (const EndedContact& e : ended_)
    for (ContactObserver* o : observers_) o->on_contact_ended(e.second);
}

}  // namespace vf::dem
