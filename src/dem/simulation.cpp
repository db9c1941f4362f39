// Set-up, the step sequence, timestep and energies of the engine. The force loops are in
// contact_forces.cpp, the integrator in integrator.cpp.
#include "virtual_finishing/dem/parallel.hpp"
#include "virtual_finishing/dem/simulation.hpp"

#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::dem {

namespace {

// Large arrays are mapped and given back to the system when freed. glibc otherwise raises its
// mmap threshold after the first large free, and the engine's arrays, which grow with every
// layer of a pour, fragment the heap: a 3 kg prism pour kept 1.8 GB resident for 90 MB of data.
void return_large_arrays_to_the_system() {
#ifdef __GLIBC__
  static const int set = mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  (void)set;
#endif
}

}  // namespace

Simulation::Simulation(MaterialTable materials, Settings settings)
    : materials_(std::move(materials)), settings_(settings), rolling_(materials_.any_rolling_friction()),
      wet_friction_(settings_.fluid.lowers_friction()) {
  return_large_arrays_to_the_system();
  if (settings_.threads > 0) omp_set_num_threads(settings_.threads);
}

int Simulation::add_body(const BodySpec& spec) {
  const int b = bodies_.size();
  const std::string what = "body " + std::to_string(b);
  if (spec.spheres.empty()) throw ConfigError(what + ": has no spheres");
  if (!spec.fixed && !(spec.mass > 0.0)) throw ConfigError(what + ": mass must be > 0");
  if (!spec.fixed && !(spec.inertia.minCoeff() > 0.0)) throw ConfigError(what + ": inertia must be > 0");
  if (spec.material < 0 || spec.material >= materials_.size()) throw ConfigError(what + ": unknown material id");
  const Quat q = spec.orientation.normalized();
  bodies_.position.push_back(spec.position);
  bodies_.velocity.push_back(spec.fixed ? Vec3::Zero() : spec.velocity);
  bodies_.orientation.push_back(q);
  bodies_.angular_velocity.push_back(spec.fixed ? Vec3::Zero() : spec.angular_velocity);
  bodies_.force.push_back(Vec3::Zero());
  bodies_.torque.push_back(Vec3::Zero());
  bodies_.mass.push_back(spec.mass);
  bodies_.inv_mass.push_back(spec.fixed ? 0.0 : 1.0 / spec.mass);
  bodies_.inertia.push_back(spec.inertia);
  bodies_.inv_inertia.push_back(spec.fixed ? Vec3::Zero() : Vec3(spec.inertia.cwiseInverse()));
  bodies_.material.push_back(spec.material);
  bodies_.first_sphere.push_back(spheres_.size());
  bodies_.sphere_count.push_back(static_cast<int>(spec.spheres.size()));
  body_length_.push_back(spec.stiffness_length > 0.0 ? spec.stiffness_length : 2.0 * spec.spheres.front().radius);
  body_watched_.push_back(0);
  pinned_.push_back(0);
  index_of_id_.push_back(b);
  id_of_index_.push_back(b);
  spin_only_.push_back(orientation_acts_on_nothing(spec.spheres, spec.inertia));
  for (const SphereSpec& s : spec.spheres) {
    if (!(s.radius > 0.0)) throw ConfigError(what + ": sphere radius must be > 0");
    spheres_.body.push_back(b);
    spheres_.offset.push_back(s.offset);
    spheres_.radius.push_back(s.radius);
    spheres_.material.push_back(spec.material);
    spheres_.stiffness_length.push_back(spec.stiffness_length > 0.0 ? spec.stiffness_length : 2.0 * s.radius);
    spheres_.walls_only.push_back(s.walls_only ? 1 : 0);
    spheres_.position.push_back(spec.position + q * s.offset);
    spheres_.force.push_back(Vec3::Zero());
    spheres_.torque.push_back(Vec3::Zero());
  }
  if (initialized_) join_running(b);
  return b;
}

// A body added to a running simulation (a workpiece dropped into the machine): it must not
// need a smaller timestep or larger wall reach than the run has; it starts under gravity alone,
// and the neighbour list is rebuilt at the next step (the sphere count changed).
void Simulation::join_running(int b) {
  const int s0 = bodies_.first_sphere[b], s1 = s0 + bodies_.sphere_count[b];
  for (int s = s0; s < s1; ++s)
    if (spheres_.radius[s] > max_radius_)
      throw ConfigError("body " + std::to_string(b) + ": a body added to a running simulation may not have spheres larger than the largest at the start (" +
                        std::to_string(max_radius_) + " m)");
  choose_timestep(false);
  const int n = spheres_.size();
  wall_slots_.resize(static_cast<std::size_t>(n) * kMaxWallContacts, WallContact{});
  wall_count_.resize(n, 0);
  bodies_.force[b] = bodies_.mass[b] * settings_.gravity;
  bodies_.torque[b].setZero();
  update_sphere_positions();
}

int Simulation::add_body_surface(int id, TriangleMesh mesh, int material) {
  if (id < 0 || id >= bodies_.size()) throw ConfigError("surface " + mesh.name + ": no body " + std::to_string(id));
  const int body = body_index(id);
  const int w = add_wall(std::move(mesh), material, MeshMotion{}, body);
  spin_only_[body] = 0;   // its surface turns with it
  pinned_[body] = 1;
  return w;
}

int Simulation::add_wall(TriangleMesh mesh, int material, MeshMotion motion) {
  return add_wall(std::move(mesh), material, motion, -1);
}

int Simulation::add_wall(TriangleMesh mesh, int material, MeshMotion motion, int body) {
  if (material < 0 || material >= materials_.size()) throw ConfigError("wall " + mesh.name + ": unknown material id");
  if (motion.kind == MeshMotion::Kind::Rotation) {
    if (!(motion.axis.norm() > 0.0)) throw ConfigError("wall " + mesh.name + ": rotation axis must not be zero");
    motion.axis.normalize();
  }
  Wall w;
  w.mesh = std::move(mesh);
  w.material = material;
  w.motion = motion;
  w.body = body;
  if (initialized_) {
    w.build_lookup(max_radius_);
    wall_poses_.emplace_back();
  }
  if (body < 0) note_machine_wall(w.mesh);
  walls_.push_back(std::move(w));
  wall_set_changed_ = true;
  if (initialized_) choose_timestep(false);
  return static_cast<int>(walls_.size()) - 1;
}

ContactCoefficients Simulation::pair_coefficients(int sa, int sb) const {
  const int ma = spheres_.material[sa], mb = spheres_.material[sb];
  const PairParams& p = materials_.pair(ma, mb);
  const double fk = settings_.stiffness_factor;
  const double k = p.stiffness > 0.0
                       ? p.stiffness
                       : series_stiffness(fk * materials_.material(ma).youngs_modulus * spheres_.stiffness_length[sa],
                                          fk * materials_.material(mb).youngs_modulus * spheres_.stiffness_length[sb]);
  const double m = effective_mass(bodies_.inv_mass[spheres_.body[sa]], bodies_.inv_mass[spheres_.body[sb]]);
  return make_coefficients(k, m, p.damping_ratio, p.friction);
}

ContactCoefficients Simulation::wall_coefficients(int s, int wall) const {
  const Wall& w = walls_[wall];
  const int ms = spheres_.material[s];
  const PairParams& p = materials_.pair(ms, w.material);
  const double fk = settings_.stiffness_factor;
  const double ls = spheres_.stiffness_length[s];
  // A machine wall's spring has the particle's size as its length (SPEC section 5); the surface
  // of a free body has that body's size.
  const double lw = w.body < 0 ? ls : body_length_[w.body];
  const double k = p.stiffness > 0.0 ? p.stiffness
                                     : series_stiffness(fk * ls * materials_.material(ms).youngs_modulus,
                                                        fk * lw * materials_.material(w.material).youngs_modulus);
  const double inv_wall_mass = w.body < 0 ? 0.0 : bodies_.inv_mass[w.body];
  const double m = effective_mass(bodies_.inv_mass[spheres_.body[s]], inv_wall_mass);
  return make_coefficients(k, m, p.damping_ratio, p.friction);
}

TimestepLimit Simulation::critical_timestep() const {
  // One representative sphere per distinct (body mass, material, stiffness length).
  std::map<std::tuple<double, int, double>, int> kinds;
  for (int s = 0; s < spheres_.size(); ++s)
    kinds.emplace(std::make_tuple(bodies_.inv_mass[spheres_.body[s]], spheres_.material[s],
                                  spheres_.stiffness_length[s]), s);
  std::vector<int> reps;
  for (const auto& kv : kinds) reps.push_back(kv.second);

  TimestepLimit best{1e300, "none"};
  auto consider = [&](double m_eff, double k, const std::string& what) {
    const double dt = 2.0 * kPi * std::sqrt(m_eff / k) / 20.0;
    if (dt < best.timestep) best = {dt, what};
  };
  for (std::size_t x = 0; x < reps.size(); ++x) {
    const int a = reps[x];
    for (std::size_t y = x; y < reps.size(); ++y) {
      const int b = reps[y];
      if (bodies_.inv_mass[spheres_.body[a]] + bodies_.inv_mass[spheres_.body[b]] == 0.0) continue;
      const ContactCoefficients c = pair_coefficients(a, b);
      consider(effective_mass(bodies_.inv_mass[spheres_.body[a]], bodies_.inv_mass[spheres_.body[b]]), c.k_n,
               materials_.material(spheres_.material[a]).name + "-" + materials_.material(spheres_.material[b]).name +
                   " (sphere-sphere)");
    }
    for (int wi = 0; wi < static_cast<int>(walls_.size()); ++wi) {
      const Wall& w = walls_[wi];
      const double inv_wall_mass = w.body < 0 ? 0.0 : bodies_.inv_mass[w.body];
      if (bodies_.inv_mass[spheres_.body[a]] + inv_wall_mass == 0.0) continue;
      const ContactCoefficients c = wall_coefficients(a, wi);
      consider(effective_mass(bodies_.inv_mass[spheres_.body[a]], inv_wall_mass), c.k_n,
               materials_.material(spheres_.material[a]).name + "-" + materials_.material(w.material).name +
                   " (sphere-wall " + w.mesh.name + ")");
    }
  }
  return best;
}

// At start the timestep is chosen; later (bodies or walls added to a running simulation) the
// chosen one is only checked against the new limit.
void Simulation::choose_timestep(bool at_start) {
  limit_ = critical_timestep();
  const double wanted = !at_start ? dt_ : settings_.timestep > 0.0 ? settings_.timestep : settings_.timestep_fraction * limit_.timestep;
  if (wanted > limit_.timestep) {
    std::ostringstream s;
    s << "dem.timestep = " << wanted << " s exceeds the stability limit " << limit_.timestep
      << " s (2 pi sqrt(m*/k_n)/20 for the pair " << limit_.pair << ")";
    throw ConfigError(s.str());
  }
  dt_ = wanted;
  if (log_ && at_start) {
    std::ostringstream s;
    s << "timestep " << dt_ << " s (critical 2 pi sqrt(m*/k_n)/20 = " << limit_.timestep << " s, set by "
      << limit_.pair << ")";
    log_(s.str());
  }
}

void Simulation::initialize() {
  if (initialized_) return;
  max_radius_ = 0.0;
  for (double r : spheres_.radius) max_radius_ = std::max(max_radius_, r);
  if (spheres_.size() == 0) throw ConfigError("the scene has no bodies");
  for (Wall& w : walls_) w.build_lookup(max_radius_);
  choose_timestep(true);
  const int n = spheres_.size();
  wall_slots_.assign(static_cast<std::size_t>(n) * kMaxWallContacts, WallContact{});
  wall_count_.assign(n, 0);
  wall_poses_.resize(walls_.size());
  initialized_ = true;
  update_sphere_positions();
  rebuild_neighbors();
  compute_forces();
  reset_step_times();
}

void Simulation::rebuild_neighbors() {
  freeze_lost_bodies();
  neighbors_.build(spheres_, bodies_, settings_.skin * 2.0 * max_radius_);
  motion_current_ = false;  // the records are by row, and the rows are numbered anew
  // The slots are numbered anew: none has a reaction until the pair loop finds its pair touching.
  const int n_pairs = neighbors_.pairs(), zero_reaction = n_pairs;
  pair_reaction_.resize(n_pairs + 1);
  pair_reaction_[zero_reaction] = PairReaction{Vec3::Zero(), Vec3::Zero()};
  reaction_of_slot_.assign(n_pairs, zero_reaction);
  balance_pair_split();
  step_clock_.lap(step_times_.neighbor);
  update_wall_proximity();
}

void Simulation::update_wall_proximity() {
  if (wall_set_changed_) wall_proximity_.prepare(walls_, max_radius_, 0.5 * neighbors_.skin());
  wall_set_changed_ = false;
  wall_list_depths(list_depth_);
  wall_proximity_.update(walls_, time_, spheres_, neighbors_.built_at(), list_depth_, bodies_);
  balance_wall_split();
  step_clock_.lap(step_times_.wall);
}

// Until the next update a centre moves up to `travel` from where the lists were built (which,
// for an update a turning wall asks for, is up to `travel` from where it is now) and the wall
// up to `travel`: its depth behind a face grows by at most 3 travel.
void Simulation::wall_list_depths(std::vector<double>& depth) const {
  const int n = spheres_.size();
  const double growth = 1.5 * neighbors_.skin();
  depth.assign(n, 0.0);
  for (int s = 0; s < n; ++s) {
    const double r = spheres_.radius[s];
    const double hold = wall_hold_depth(r, spheres_.stiffness_length[s]);
    if (hold <= r) continue;
    for (int k = 0; k < wall_count_[s]; ++k) {
      const WallContact& c = wall_contact(s, k);
      if (!walls_[c.mesh].is_body_surface() && c.overlap - r + growth > r) {
        depth[s] = hold;
        break;
      }
    }
  }
}

// The weights are rough costs in units of a pair that does not touch (a distance test): a row's
// own record and sums, and a touching pair's force law. They only move the cuts between threads.
void Simulation::balance_pair_split() {
  pair_split_.balance(neighbors_.rows(), omp_get_max_threads(), [this](int r) {
    int touching = 0;
    for (int k = neighbors_.row_start(r); k < neighbors_.row_start(r + 1); ++k) touching += neighbors_.touching(k);
    return 2.0 + (neighbors_.row_start(r + 1) - neighbors_.row_start(r)) + 4.0 * touching;
  });
}

// In units of a row far from every wall (two scattered reads and a skip): a sphere near a wall
// copies its contacts and tests its listed triangles; one near a free body's surface also
// queries that surface's grid and tests a cell's triangles (counted as 8).
void Simulation::balance_wall_split() {
  const int* order = neighbors_.spatial_order();
  wall_split_.balance(neighbors_.rows(), omp_get_max_threads(), [this, order](int r) {
    const int s = order[r];
    if (!wall_proximity_.near_wall(s)) return 1.0;
    return 13.0 + 4.0 * (wall_proximity_.listed_triangles(s) + (wall_proximity_.near_body_surface(s) ? 8 : 0));
  });
}

void Simulation::step() {
  if (!initialized_) initialize();
  step_clock_.start();
  bool moved = kick_drift_place(0.5 * dt_, dt_);
  time_ += dt_;
  if (!constraints_.empty()) {
    apply_constraints_position();
    update_sphere_positions();
    motion_current_ = false;
    moved = neighbors_.needs_rebuild(spheres_);
  }
  const bool resort = resort_due();
  if (resort) resort_bodies();
  step_clock_.lap(step_times_.other);
  if (moved || resort)
    rebuild_neighbors();
  else if (wall_set_changed_ || wall_proximity_.outdated(walls_, time_, bodies_))
    update_wall_proximity();
  compute_forces();
  const int unstable = kick(0.5 * dt_);
  apply_constraints_velocity();
  ++steps_;
  // The kick has looked at every body as it left it; the constraints then change some velocities.
  check_stability(constraints_.empty() ? unstable : first_unstable_body());
  notify_observers();
  step_clock_.lap(step_times_.other);
  ++step_times_.steps;
}

void Simulation::run_until(double t_end) {
  if (!initialized_) initialize();
  while (time_ + 0.5 * dt_ < t_end) step();
}

void Simulation::update_sphere_positions() {
  const int nb = bodies_.size();
#pragma omp parallel for schedule(static) if (nb >= kMinParallelItems)
  for (int b = 0; b < nb; ++b) place_spheres(b);
}

int Simulation::first_unstable_body() const {
  const int nb = bodies_.size();
  int bad = nb;
#pragma omp parallel for schedule(static) reduction(min : bad) if (nb >= kMinParallelItems)
  for (int b = 0; b < nb; ++b)
    if (!moving_sanely(b) && b < bad) bad = b;
  return bad;
}

void Simulation::check_stability(int bad) {
  largest_overlap_ratio_ = std::max(largest_overlap_ratio_, worst_overlap_ratio_);
  const int nb = bodies_.size();
  const bool overlap_bad = worst_overlap_ratio_ > settings_.max_overlap_fraction;
  if (bad == nb && !overlap_bad) return;

  std::ostringstream s;
  s << "unstable run at t = " << time_ << " s (step " << steps_ << "): ";
  if (bad < nb) {
    s << "body " << body_id(bad) << " at (" << bodies_.position[bad].transpose() << ") m has speed "
      << bodies_.velocity[bad].norm() << " m/s (limit dem.max_speed = " << settings_.max_speed << " m/s)";
  } else {
    s << "an overlap reached " << 100.0 * worst_overlap_ratio_ << " % of the body size L (limit "
      << "dem.max_overlap_fraction = " << settings_.max_overlap_fraction << ")" << deepest_contact_text();
  }
  s << ". Likely cause: the timestep " << dt_ << " s is too large for the stiffness (critical " << limit_.timestep
    << " s, set by " << limit_.pair << "), the stiffness factor f_k = " << settings_.stiffness_factor
    << " is too low for the load, or bodies were placed overlapping.";
  throw InstabilityError(s.str());
}

std::string Simulation::deepest_contact_text() const {
  int sphere = -1;
  double deepest = -1.0;
  for (int k = 0; k < neighbors_.pairs(); ++k) {
    if (!neighbors_.touching(k)) continue;
    const int a = neighbors_.first_of(k), b = neighbors_.partner(k);
    const double ratio = neighbors_.history(k).overlap / (2.0 * std::min(spheres_.radius[a], spheres_.radius[b]));
    if (ratio > deepest) std::tie(deepest, sphere) = std::make_tuple(ratio, a);
  }
  for (int sp = 0; sp < spheres_.size(); ++sp)
    for (int k = 0; k < wall_count_[sp]; ++k) {
      const double ratio = wall_contact(sp, k).overlap / (2.0 * spheres_.radius[sp]);
      if (ratio > deepest) std::tie(deepest, sphere) = std::make_tuple(ratio, sp);
    }
  if (sphere < 0) return "";

  struct Touch {
    double ratio, force;
    std::string what;
  };
  std::vector<Touch> touches;   // every contact of that sphere
  for (int k = 0; k < neighbors_.pairs(); ++k) {
    const int a = neighbors_.first_of(k), b = neighbors_.partner(k);
    if (!neighbors_.touching(k) || (a != sphere && b != sphere)) continue;
    const PairHistory& h = neighbors_.history(k);
    touches.push_back({h.overlap / (2.0 * std::min(spheres_.radius[a], spheres_.radius[b])), h.normal_force,
                       "body " + std::to_string(body_id(spheres_.body[a == sphere ? b : a]))});
  }
  for (int k = 0; k < wall_count_[sphere]; ++k) {
    const WallContact& c = wall_contact(sphere, k);
    touches.push_back({c.overlap / (2.0 * spheres_.radius[sphere]), c.normal_force, "wall " + walls_[c.mesh].mesh.name});
  }
  std::sort(touches.begin(), touches.end(), [](const Touch& x, const Touch& y) { return x.ratio > y.ratio; });
  std::sort(touches.begin() + 1, touches.end(), [](const Touch& x, const Touch& y) { return x.force > y.force; });
  const int body = spheres_.body[sphere];
  std::ostringstream s;
  s << " between body " << body_id(body) << " at (" << bodies_.position[body].transpose() << ") m and "
    << touches.front().what << " (F_n = " << touches.front().force << " N)";
  const std::size_t shown = std::min<std::size_t>(touches.size(), 4);
  for (std::size_t k = 1; k < shown; ++k)
    s << (k == 1 ? "; the largest other forces on it: " : ", ") << touches[k].what << " " << touches[k].force << " N";
  return s.str();
}

void Simulation::set_wall_motion(int w, const MeshMotion& motion) {
  Wall& wall = walls_.at(w);
  if (wall.body >= 0) throw ConfigError("wall " + wall.mesh.name + ": the surface of a body moves with the body");
  if ((WallPose::of_motion(wall.motion, time_).rotation - WallPose::of_motion(motion, time_).rotation).norm() > 1e-12)
    throw ConfigError("wall " + wall.mesh.name + ": a new motion must start from the wall's present pose");
  wall.motion = motion;
  if (wall.motion.kind == MeshMotion::Kind::Rotation) wall.motion.axis.normalize();
  wall_set_changed_ = true;
}

double Simulation::largest_sphere_overlap() const {
  double worst = 0.0;
  for (int k = 0; k < neighbors_.pairs(); ++k) {
    if (!neighbors_.touching(k)) continue;
    const PairHistory& h = neighbors_.history(k);
    const double l = std::min(spheres_.stiffness_length[neighbors_.first_of(k)], spheres_.stiffness_length[neighbors_.partner(k)]);
    worst = std::max(worst, h.overlap / l);
  }
  return worst;
}

int Simulation::sphere_contact_count() const {
  int n = 0;
  for (int k = 0; k < neighbors_.pairs(); ++k) n += neighbors_.touching(k) ? 1 : 0;
  return n;
}

Vec3 Simulation::wall_load(int w) const {
  Vec3 f = Vec3::Zero();
  for (int s = 0; s < spheres_.size(); ++s)
    for (int k = 0; k < wall_count_[s]; ++k) {
      const WallContact& c = wall_contact(s, k);
      if (c.mesh == w) f -= c.force;
    }
  return f;
}

double Simulation::kinetic_energy() const {
  double e = 0.0;
  for (int b = 0; b < bodies_.size(); ++b) {
    if (bodies_.is_fixed(b)) continue;
    const Eigen::Matrix3d r = bodies_.orientation[b].toRotationMatrix();
    const Vec3 w_body = r.transpose() * bodies_.angular_velocity[b];
    e += 0.5 * bodies_.mass[b] * bodies_.velocity[b].squaredNorm() +
         0.5 * w_body.dot(bodies_.inertia[b].cwiseProduct(w_body));
  }
  return e;
}

double Simulation::elastic_energy() const {
  double e = 0.0;
  for (int k = 0; k < neighbors_.pairs(); ++k) {
    if (!neighbors_.touching(k)) continue;
    const PairHistory& h = neighbors_.history(k);
    e += 0.5 * h.coefficients.k_n * (h.overlap * h.overlap + h.spring.squaredNorm());
  }
  for (int s = 0; s < spheres_.size(); ++s)
    for (int k = 0; k < wall_count_[s]; ++k) {
      const WallContact& wc = wall_contact(s, k);
      const ContactCoefficients c = wall_coefficients(s, wc.mesh);
      e += 0.5 * c.k_n * (wc.overlap * wc.overlap + wc.spring.squaredNorm());
    }
  return e;
}

}  // namespace vf::dem
