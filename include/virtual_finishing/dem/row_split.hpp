// Contiguous ranges of rows, one per thread, cut so that each thread gets about the same work.
//
// A static split gives every thread the same number of rows; in spatial order the rows of a
// dense bed, of the bodies still falling onto it or of the spheres at a wall carry very different
// work, and a thread that finishes early waits at the loop's barrier. Chunks handed out
// dynamically balance that but send the rows' data between the cores every step. A split
// weighted by each row's work (its pairs, its wall triangles), cut once per neighbour-list build,
// keeps both: every thread keeps its rows from step to step, and the ranges are about equal.
//
// Which thread computes a row never changes what is computed for it, and the ranges are in row
// order: results do not depend on the split.
#pragma once

#include <utility>
#include <vector>

namespace vf::dem {

class RowSplit {
 public:
  // Cuts rows [0, n) into `parts` ranges of about equal total weight(r) (weights >= 0).
  template <class Weight>
  void balance(int n, int parts, Weight weight) {
    n_ = n;
    start_.assign(parts + 1, n);
    start_[0] = 0;
    sum_.resize(n);
    double total = 0.0;
    for (int r = 0; r < n; ++r) sum_[r] = total += weight(r);
    int part = 1;
    for (int r = 0; r < n && part < parts; ++r)
      while (part < parts && sum_[r] >= total * part / parts) start_[part++] = r + 1;
  }

  // Thread t's rows of [0, n) in a team of `team` threads: the balanced range when the split
  // was cut for these rows and this team, an even split otherwise (one thread takes every row).
  std::pair<int, int> range(int t, int team, int n) const {
    if (n == n_ && team == static_cast<int>(start_.size()) - 1) return {start_[t], start_[t + 1]};
    const long rows = n;
    return {static_cast<int>(rows * t / team), static_cast<int>(rows * (t + 1) / team)};
  }

 private:
  int n_ = 0;
  std::vector<int> start_{0};
  std::vector<double> sum_;  // weight of rows [0, r], kept from cut to cut
};

}  // namespace vf::dem
