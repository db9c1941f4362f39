// Saved body states (a settled fill), so that the next run with the same media and machine
// starts from the settled bed instead of refilling.
#pragma once

#include <string>
#include <vector>

#include "virtual_finishing/dem/simulation.hpp"

namespace vf::dem {

struct BodyState {
  Vec3 position;          // m
  Quat orientation;       // principal frame -> world
  Vec3 velocity;          // m/s
  Vec3 angular_velocity;  // rad/s, world
};

// The states of the bodies with ids [first, first + count) of a simulation, in id order.
std::vector<BodyState> body_states(const Simulation& sim, int first, int count);

// Text file: a header line with `key` (what the states belong to: media, count, machine) and
// the time, then one line per body with 13 numbers at full precision (exact round trip).
void save_states(const std::string& path, const std::string& key, double time, const std::vector<BodyState>& states);

// Reads a file written by save_states; throws ConfigError naming the file when it is missing,
// truncated or corrupt, or when its key is not `key` (a fill of other media or another machine).
std::vector<BodyState> load_states(const std::string& path, const std::string& key);

}  // namespace vf::dem
