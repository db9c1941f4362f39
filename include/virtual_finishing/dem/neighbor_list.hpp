// Sphere-sphere broad phase: a uniform cell grid and a half neighbour list with a skin.
// The list is rebuilt when any sphere has moved more than half the skin since the last build;
// the tangential history of pairs in contact is carried over to the new list.
#pragma once

#include <vector>

#include "virtual_finishing/dem/bodies.hpp"
#include "virtual_finishing/dem/contact_law.hpp"

namespace vf::dem {

// History of one sphere-sphere pair, kept while the spheres touch (whether they touch is
// NeighborList::touching, kept apart so that the force loop reads one byte for a pair that
// does not touch). One cache line: what the force needs from the last step.
struct alignas(64) PairHistory {
  ContactCoefficients coefficients{};  // of this pair, set when the contact starts
  Vec3 spring = Vec3::Zero();   // m, accumulated tangential displacement
  double overlap = 0.0;         // m, overlap at the previous step (0: not touching)
  double normal_force = 0.0;    // N, F_n at the previous step
};

// What observers are told of a pair beyond its history, kept only while one of its bodies is
// watched (the force never reads it, and most pairs of a machine run are never watched).
struct PairObservation {
  double start_time = -1.0;     // s, first step the contact was watched (< 0: not yet)
  double work_loading = 0.0;    // J
  double work_total = 0.0;      // J
  double work_sliding = 0.0;    // J
  double peak_force = 0.0;      // N
};

class NeighborList {
 public:
  // Rebuilds the pairs (i < j, different bodies, not both fixed, of one kind: SphereStore::walls_only)
  // closer than r_i + r_j + skin.
  void build(const SphereStore& spheres, const BodyStore& bodies, double skin);
  // The spheres were numbered anew (sphere i is now new_of_old[i]): the touching pairs keep their
  // history under the new numbers, as if the last build had been made with them (a pair whose
  // members change order has its tangential spring turned round). Spheres that joined since the
  // last build (numbers from its count on) have no pairs yet. Call build() next: until then only
  // the history is valid.
  void renumber(const std::vector<int>& new_of_old);
  // True when some sphere moved more than half the skin since the last build.
  bool needs_rebuild(const SphereStore& spheres) const;
  // The same test for one sphere s now at p (the list must have been built for this many spheres).
  bool built_for(int n_spheres) const { return static_cast<int>(built_at_.size()) == n_spheres; }
  bool moved_too_far(int s, const Vec3& p) const { return (p - built_at_[s]).squaredNorm() > 0.25 * skin_ * skin_; }

  int rows() const { return static_cast<int>(row_start_.size()) - 1; }
  int pairs() const { return static_cast<int>(partner_.size()); }
  int rebuild_count() const { return rebuilds_; }

  // The rows are stored in spatial order (see spatial_order): the pairs of sphere
  // spatial_order()[r] as first member are [row_start(r), row_start(r+1)), so a loop over the
  // spheres in that order reads the pair arrays front to back.
  int row_start(int r) const { return row_start_[r]; }
  int partner(int k) const { return partner_[k]; }
  int partner_row(int k) const { return partner_row_[k]; }  // the row of partner(k)
  int row_of(int s) const { return row_of_[s]; }              // the row of sphere s
  // Pairs in which the sphere of row r is the second member (for gathering reaction forces), in
  // the order of their first member's index: [reverse_start(r), reverse_start(r+1)).
  int reverse_start(int r) const { return reverse_start_[r]; }
  int reverse_pair(int q) const { return reverse_pair_[q]; }
  // Where pair k stands in that order: whatever is indexed by it is gathered front to back.
  int reverse_slot(int k) const { return reverse_slot_[k]; }
  // Whether pair reverse_pair(q) touches, stored in reverse order: the observers' pass reads these
  // front to back instead of one byte of touching() per pair at random.
  bool touching_at_slot(int q) const { return touching_by_slot_[q] != 0; }
  int first_of(int k) const { return first_[k]; }

  PairHistory& history(int k) { return history_[k]; }
  const PairHistory& history(int k) const { return history_[k]; }
  PairObservation& observation(int k) { return observation_[k]; }
  const PairObservation& observation(int k) const { return observation_[k]; }
  bool touching(int k) const { return touching_[k] != 0; }
  void set_touching(int k, bool on) { touching_[k] = touching_by_slot_[reverse_slot_[k]] = on ? 1 : 0; }
  // All spheres, cell by cell of the last build's grid: neighbours in space are near in this order.
  const int* spatial_order() const { return cell_items_.data(); }
  // Where the spheres were at the last build: until the next one none is farther than half the skin from it.
  const std::vector<Vec3>& built_at() const { return built_at_; }
  double skin() const { return skin_; }

 private:

  double skin_ = 0.0;
  int rebuilds_ = 0;
  std::vector<Vec3> built_at_;
  std::vector<int> row_start_{0};
  std::vector<int> row_of_;  // sphere -> its row (its place in spatial order)
  std::vector<int> partner_;
  std::vector<int> partner_row_;
  std::vector<int> first_;
  std::vector<int> reverse_start_;
  std::vector<int> reverse_pair_;
  std::vector<int> reverse_slot_;  // inverse of reverse_pair_
  std::vector<PairHistory> history_;
  std::vector<PairObservation> observation_;
  std::vector<unsigned char> touching_;
  // touching_ again, by reverse slot. build() and set_touching() are the only writers of either,
  // so the two stay in step (test Determinism.ObserversHearOfEveryWatchedPairOnce checks it).
  std::vector<unsigned char> touching_by_slot_;
  // Scratch reused between builds.
  std::vector<int> cell_of_, cell_start_, cell_items_, old_row_of_;
  struct CellSphere {  // what the pair search reads of a sphere, stored in cell order
    Vec3 position;
    double radius;
    int index, body;
    unsigned char fixed, walls_only;
  };
  std::vector<CellSphere> cell_spheres_;
  std::vector<std::vector<int>> candidates_by_thread_;  // the search's scratch row, per thread
  // The next build's arrays, swapped in: no allocation in the step loop once the list has
  // reached its size.
  std::vector<int> row_start_next_, partner_next_, first_next_, fill_;
  std::vector<PairHistory> history_next_;
  std::vector<PairObservation> observation_next_;
  std::vector<unsigned char> touching_next_;
  std::vector<std::vector<int>> rows_;  // the search's rows, by row (spatial order), not by sphere
};

}  // namespace vf::dem
