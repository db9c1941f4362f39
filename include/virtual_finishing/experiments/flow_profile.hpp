// The flow field of a machine run (issue 3): mean tangential and vertical media speed in radial
// bins and the bed's top, averaged over the last `window` of simulated time before the run's end.
// The frames are summed in blocks of that length counted back from the end, so that a run that
// stops early (on request, or unstable) still has the last whole block before its stop.
#pragma once

#include <vector>

#include "virtual_finishing/dem/simulation.hpp"

namespace vf::experiments {

struct FlowProfile {
  std::vector<double> tangential, vertical, top;  // m/s, m/s, m per radial bin: sums, sums, highest centre (NaN: none)
  std::vector<long> count;                        // body samples per bin
  double from = 0.0, to = 0.0;                    // s, simulated time of the first and last frame summed

  explicit FlowProfile(int bins = 0);
  long samples() const;
};

class FlowWindows {
 public:
  // `bins` radial bins over the bowl radius; blocks of `window` s ending at `t_end`.
  FlowWindows(int bins, double bowl_radius, double t_end, double window);
  // One frame: the first `media_count` bodies are the media.
  void add(const dem::Simulation& sim, int media_count);
  // A run that ran to t_end: its frames of the last `window` (as many as fell there); one that
  // stopped before: the last whole block before its stop (no samples when there is none).
  FlowProfile result(bool ran_to_end) const;

 private:
  long block_of(double t) const;  // 0: the last `window` before t_end, 1: the one before, ...

  double bowl_radius_, t_end_, window_;
  long block_ = -1;             // of the frames in current_ (-1: none yet)
  bool current_whole_ = false;  // current_ holds its block from its start
  FlowProfile current_, last_whole_;
};

}  // namespace vf::experiments
