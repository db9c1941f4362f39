// The contacts on the pieces' surfaces as recorders use them: every ended media contact in the
// piece's own frame with its surface region, and the load on one region (the sensor's contact
// body) sampled evenly, which is what a load cell there would feel. ROS-free: the simulator
// node and the offline runner turn these into messages.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "virtual_finishing/dem/simulation.hpp"
#include "virtual_finishing/experiments/run_layout.hpp"

namespace vf::experiments {

// One ended contact of a media body with a piece's surface; vectors in the piece's frame.
struct PieceContact {
  int piece = -1;                 // index into RunLayout::pieces
  std::string region;             // surface region of the touched triangle
  std::string media_type;         // media group of the touching body ("" if none)
  double start_time = 0, duration = 0;   // s
  dem::Vec3 point, normal;        // m; unit, out of the surface
  double peak_normal_force = 0;   // N
  dem::Vec3 tangential_force;     // N, on the media
  dem::Vec3 slip_velocity;        // m/s, media relative to the surface
  double work_loading = 0, work_total = 0;  // J
  double work_sliding = 0;        // J, friction work: integral of |F_t| |slip velocity| dt
  // The contact law's coefficients for this pair, so a contact can be replayed (diagnosis).
  double stiffness = 0;           // k_n, N/m
  double effective_mass = 0;      // m*, kg
  double damping_ratio = 0;       // zeta, -
};

// Evenly sampled load on one region of one piece.
struct RegionLoad {
  int piece = -1;
  std::string region;
  double start_time = 0;          // s, time of the first sample
  double period = 0;              // s
  std::vector<double> force;      // N, summed F_n projected on the piece's +z axis (pressing in)
  std::vector<std::uint16_t> contacts;  // media touching the region at each sample
};

class ContactStream : public dem::ContactObserver {
 public:
  // Samples the load on every piece region named `load_region` every `sample_period` seconds.
  ContactStream(double sample_period, std::string load_region);

  // Attach with sim.add_observer(this) and call again whenever the layout changes.
  void set_layout(const dem::Simulation& sim, const RunLayout& layout);

  void on_step(double time, const std::vector<dem::ContactState>& active) override;
  void on_contact_ended(const dem::ContactRecord& record) override;

  // What accumulated since the last call.
  std::vector<PieceContact> take_contacts();
  std::vector<RegionLoad> take_loads();

 private:
  int piece_of_contact(const dem::ContactState& c) const;
  const std::string& region_of(const dem::ContactState& c) const;

  double period_;
  std::string load_region_;
  const dem::Simulation* sim_ = nullptr;
  RunLayout layout_;
  std::vector<PieceContact> contacts_;
  // Per piece: samples not yet taken, the time of the next sample.
  std::vector<RegionLoad> loads_;
  std::vector<double> next_sample_;
  std::vector<double> load_now_;
  std::vector<std::uint16_t> touching_now_;
  std::vector<dem::Vec3> axis_now_;   // each piece's +z in world this step
};

// The pose of a piece's own frame in world: rotation and origin.
dem::Quat piece_orientation(const dem::Simulation& sim, const PieceInfo& p);
dem::Vec3 piece_origin(const dem::Simulation& sim, const PieceInfo& p);

}  // namespace vf::experiments
