#include "virtual_finishing/experiments/flow_profile.hpp"

#include <algorithm>
#include <cmath>

namespace vf::experiments {

FlowProfile::FlowProfile(int bins)
    : tangential(bins), vertical(bins), top(bins, std::nan("")), count(bins) {}

long FlowProfile::samples() const {
  long n = 0;
  for (long c : count) n += c;
  return n;
}

FlowWindows::FlowWindows(int bins, double bowl_radius, double t_end, double window)
    : bowl_radius_(bowl_radius), t_end_(t_end), window_(window), current_(bins), last_whole_(bins) {}

long FlowWindows::block_of(double t) const {
  if (t >= t_end_ - window_) return 0;
  if (window_ <= 0.0) return 1;  // only the frame at the end is averaged
  // Capped so that a tiny window cannot overflow the count (blocks that far back are never whole).
  return static_cast<long>(std::min(std::ceil((t_end_ - t) / window_), 1e15)) - 1;
}

void FlowWindows::add(const dem::Simulation& sim, int media_count) {
  const long block = block_of(sim.time());
  if (block != block_) {
    if (block_ >= 0 && current_whole_) last_whole_ = current_;
    // Entered from the block before, or at its very start (the disc's start on a block boundary).
    current_whole_ = window_ > 0.0 && (block_ >= 0 || sim.time() <= t_end_ - (block + 1) * window_ + 0.5 * sim.timestep());
    current_ = FlowProfile(static_cast<int>(current_.count.size()));
    current_.from = sim.time();
    block_ = block;
  }
  current_.to = sim.time();
  const int bins = static_cast<int>(current_.count.size());
  const dem::BodyStore& b = sim.bodies();
  for (int i = 0; i < media_count; ++i) {
    if (b.is_fixed(i)) continue;  // lost from the machine (media are never fixed otherwise)
    const dem::Vec3& x = b.position[i];
    const double r = x.head<2>().norm();
    const int k = std::min(bins - 1, static_cast<int>(r / bowl_radius_ * bins));
    const dem::Vec3 t = r > 0.0 ? dem::Vec3(-x.y() / r, x.x() / r, 0.0) : dem::Vec3::Zero();
    current_.tangential[k] += b.velocity[i].dot(t);
    current_.vertical[k] += b.velocity[i].z();
    current_.top[k] = std::isnan(current_.top[k]) ? x.z() : std::max(current_.top[k], x.z());
    ++current_.count[k];
  }
}

FlowProfile FlowWindows::result(bool ran_to_end) const {
  if (ran_to_end) return block_ == 0 ? current_ : FlowProfile(static_cast<int>(current_.count.size()));
  return last_whole_;
}

}  // namespace vf::experiments
