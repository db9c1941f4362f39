// Contiguous ranges of rows, one per thread, cut so that each thread gets about the same work.
//
// A static split gives every thread the same number of rows; in spatial order the rows of a
// dense bed, of the bodies still falling onto it or of the spheres at a wall carry very different
// work, and a thread that finishes early waits at the loop's barrier. Chunks handed out
// dynamically balance that but send the rows' data between the cores every step. A split
// weighted by each row's work (its pairs, its wall triangles), cut once per neighbour-list build,
// keeps both: every thread keeps its rows from step to step, and the ranges are about equal.
//
// A count of pairs or triangles is not the time, though: rows at the bottom of a bed cost more per
// pair than rows at its top (seen 34 % apart between two threads at N = 5,000), and one core may
// run slower than the other. So the loops report each thread's busy time, and the next cut
// scales every row's weight by the time per weight that the range it was in took: the cuts follow
// the measured time, still once per build.
//
// Which thread computes a row never changes what is computed for it, and the ranges are in row
// order: results do not depend on the split, so a split fed by clocks keeps them deterministic.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

namespace vf::dem {

class RowSplit {
 public:
  // Cuts rows [0, n) into `parts` ranges of about equal total weight(r) (weights >= 0), each
  // row's weight scaled by the time per weight of its range since the last cut (when every
  // thread of the same team reported time for the same rows).
  template <class Weight>
  void balance(int n, int parts, Weight weight) {
    const std::vector<double> scale = time_per_weight(n, parts);
    const std::vector<int> old_start = start_;
    n_ = n;
    start_.assign(parts + 1, n);
    start_[0] = 0;
    sum_.resize(n);
    weight_.resize(n);
    double total = 0.0;
    for (int r = 0, old = 0; r < n; ++r) {
      while (!scale.empty() && r >= old_start[old + 1]) ++old;
      weight_[r] = weight(r);
      sum_[r] = total += scale.empty() ? weight_[r] : weight_[r] * scale[old];
    }
    int part = 1;
    for (int r = 0; r < n && part < parts; ++r)
      while (part < parts && sum_[r] >= total * part / parts) start_[part++] = r + 1;
    busy_.assign(parts, 0.0);
  }

  // Thread t's busy time (s) in its range of a loop over these rows; summed until the next cut.
  // Each thread writes its own element.
  void add_busy(int t, double seconds) {
    if (t < static_cast<int>(busy_.size())) busy_[t] += seconds;
  }

  // Thread t's rows of [0, n) in a team of `team` threads: the balanced range when the split
  // was cut for these rows and this team, an even split otherwise (one thread takes every row).
  std::pair<int, int> range(int t, int team, int n) const {
    if (n == n_ && team == static_cast<int>(start_.size()) - 1) return {start_[t], start_[t + 1]};
    const long rows = n;
    return {static_cast<int>(rows * t / team), static_cast<int>(rows * (t + 1) / team)};
  }

 private:
  // Per range of the last cut, its time per weight over the mean time per weight; empty when the
  // clocks do not say (another team or other rows, a range without time or weight). A ratio is
  // kept within [1/2, 2]: a thread that the system paused for a while does not lose its rows.
  std::vector<double> time_per_weight(int n, int parts) const {
    if (n != n_ || parts != static_cast<int>(busy_.size()) || parts < 2) return {};
    std::vector<double> rate(parts);
    double mean = 0.0;
    for (int t = 0; t < parts; ++t) {
      double w = 0.0;
      for (int r = start_[t]; r < start_[t + 1]; ++r) w += weight_[r];
      if (!(w > 0.0) || !(busy_[t] > 0.0)) return {};
      mean += (rate[t] = busy_[t] / w) / parts;
    }
    for (double& x : rate) x = std::clamp(x / mean, 0.5, 2.0);
    return rate;
  }

  int n_ = 0;
  std::vector<int> start_{0};
  std::vector<double> sum_;     // scaled weight of rows [0, r], kept from cut to cut
  std::vector<double> weight_;  // each row's own weight at the last cut
  std::vector<double> busy_;    // s, each range's busy time since the last cut
};

}  // namespace vf::dem
