#include "virtual_finishing/experiments/contact_stream.hpp"

#include <cmath>
#include <utility>

namespace vf::experiments {

using namespace vf::dem;

Quat piece_orientation(const Simulation& sim, const PieceInfo& p) {
  return (sim.bodies().orientation[p.body] * p.frame_rotation).normalized();
}

Vec3 piece_origin(const Simulation& sim, const PieceInfo& p) {
  return sim.bodies().position[p.body] + sim.bodies().orientation[p.body] * p.frame_origin;
}

ContactStream::ContactStream(double sample_period, std::string load_region)
    : period_(sample_period), load_region_(std::move(load_region)) {}

void ContactStream::set_layout(const Simulation& sim, const RunLayout& layout) {
  sim_ = &sim;
  for (std::size_t k = layout_.pieces.size(); k < layout.pieces.size(); ++k) {
    const TriangleMesh& m = sim.walls()[layout.pieces[k].surface_wall].mesh;
    bool has_region = false;
    for (const std::string& n : m.region_names) has_region = has_region || n == load_region_;
    RegionLoad load;
    load.piece = has_region ? static_cast<int>(k) : -1;
    load.region = load_region_;
    load.start_time = sim.time();
    load.period = period_;
    loads_.push_back(load);
    next_sample_.push_back(sim.time());
    load_now_.push_back(0.0);
    touching_now_.push_back(0);
  }
  layout_ = layout;
}

int ContactStream::piece_of_contact(const ContactState& c) const {
  if (c.mesh < 0 || c.body_b < 0) return -1;
  for (std::size_t k = 0; k < layout_.pieces.size(); ++k)
    if (layout_.pieces[k].surface_wall == c.mesh) return static_cast<int>(k);
  return -1;
}

const std::string& ContactStream::region_of(const ContactState& c) const {
  const TriangleMesh& m = sim_->walls()[c.mesh].mesh;
  return m.region_names[m.region[c.triangle]];
}

void ContactStream::on_step(double time, const std::vector<ContactState>& active) {
  if (!sim_) return;
  const std::size_t n = layout_.pieces.size();
  // The load cell reads along the piece's +z axis; contact normals point out of the surface.
  axis_now_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    load_now_[k] = 0.0;
    touching_now_[k] = 0;
    axis_now_[k] = piece_orientation(*sim_, layout_.pieces[k]) * Vec3::UnitZ();
  }
  for (const ContactState& c : active) {
    const int k = piece_of_contact(c);
    if (k < 0 || loads_[k].piece < 0 || region_of(c) != load_region_) continue;
    load_now_[k] += c.normal_force * c.normal.dot(axis_now_[k]);
    ++touching_now_[k];
  }
  // Each sample takes the load of the first step at or after its time.
  const double eps = 1e-9 * period_;
  for (std::size_t k = 0; k < n; ++k) {
    if (loads_[k].piece < 0) continue;
    while (next_sample_[k] <= time + eps) {
      loads_[k].force.push_back(load_now_[k]);
      loads_[k].contacts.push_back(touching_now_[k]);
      next_sample_[k] = loads_[k].start_time + static_cast<double>(loads_[k].force.size()) * period_;
    }
  }
}

void ContactStream::on_contact_ended(const ContactRecord& record) {
  if (!sim_) return;
  const ContactState& c = record.last;
  const int k = piece_of_contact(c);
  if (k < 0 || c.body_a == layout_.pieces[k].body) return;
  const PieceInfo& p = layout_.pieces[k];
  const Quat to_piece = piece_orientation(*sim_, p).conjugate();
  PieceContact pc;
  pc.piece = k;
  pc.region = region_of(c);
  const int media_id = sim_->body_id(c.body_a);  // the groups are ranges of ids
  for (const MediaGroup& g : layout_.media)
    if (g.holds(media_id)) pc.media_type = g.name;
  pc.start_time = c.start_time;
  pc.duration = record.duration();
  pc.point = to_piece * (c.point - piece_origin(*sim_, p));
  pc.normal = to_piece * c.normal;
  pc.peak_normal_force = c.peak_normal_force;
  pc.tangential_force = to_piece * c.tangential_force;
  pc.slip_velocity = to_piece * c.slip_velocity;
  pc.work_loading = c.work_loading;
  pc.work_total = c.work_total;
  pc.work_sliding = c.work_sliding;
  if (c.mesh >= 0 && c.sphere_a >= 0) {
    const dem::ContactCoefficients k = sim_->wall_coefficients(c.sphere_a, c.mesh);
    pc.stiffness = k.k_n;
    const int wall_body = sim_->walls()[c.mesh].body;
    pc.effective_mass = dem::effective_mass(sim_->bodies().inv_mass[c.body_a],
                                            wall_body < 0 ? 0.0 : sim_->bodies().inv_mass[wall_body]);
    pc.damping_ratio = k.c_n / (2.0 * std::sqrt(pc.effective_mass * k.k_n));
  }
  contacts_.push_back(std::move(pc));
}

std::vector<PieceContact> ContactStream::take_contacts() { return std::exchange(contacts_, {}); }

std::vector<RegionLoad> ContactStream::take_loads() {
  std::vector<RegionLoad> out;
  for (RegionLoad& l : loads_) {
    if (l.piece < 0 || l.force.empty()) continue;
    out.push_back(l);
    l.start_time += static_cast<double>(l.force.size()) * l.period;
    l.force.clear();
    l.contacts.clear();
  }
  return out;
}

}  // namespace vf::experiments
