// Where the steps' computation time goes, in the parts that LIGGGHTS's timer breakdown names
// (Pair, Neigh, the rest), so that a benchmark can set the two codes side by side part by part.
#pragma once

#include <chrono>

namespace vf::dem {

// Wall-clock seconds spent in each part of the steps since the counts were reset.
struct StepTimes {
  double pair = 0.0;      // s, sphere-sphere forces: the force loop and the gather of its reactions
  double neighbor = 0.0;  // s, neighbour-list builds, the split of their rows between threads and
                          //   the reset of the reactions' slot index
  double wall = 0.0;      // s, sphere-wall contacts and the wall lists of the spheres near walls
  double other = 0.0;     // s, integration, body forces, constraints, stability check, observers
  long steps = 0;         // -, steps these times cover
  double total() const { return pair + neighbor + wall + other; }
};

// Books the time since the last lap (or start) to the part named at each lap: a few clock reads
// per step, against about a millisecond of computation for a bed of 17,000 spheres.
class StepClock {
 public:
  void start() { last_ = Clock::now(); }
  void lap(double& part) {
    const Clock::time_point now = Clock::now();
    part += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point last_ = Clock::now();
};

}  // namespace vf::dem
