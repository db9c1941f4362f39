#include "virtual_finishing/dem/cell_grid.hpp"
#include "virtual_finishing/dem/parallel.hpp"
#include "virtual_finishing/dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

namespace vf::dem {

void NeighborList::build(const SphereStore& spheres, const BodyStore& bodies, double skin) {
  const int n = spheres.size();
  skin_ = skin;
  ++rebuilds_;
  built_at_ = spheres.position;

  // Uniform grid over the spheres' bounding box. A cell is half the largest cutoff wide where the
  // grid stays small, so every partner of a sphere lies within two cells of its own: the 125 cells
  // searched hold 1.7 times fewer candidates than the 27 cells of cutoff width (a clump bed has
  // hundreds of sub-spheres in those).
  double r_max = 0.0;
  for (int i = 0; i < n; ++i) r_max = std::max(r_max, spheres.radius[i]);
  const std::pair<Vec3, Vec3> box = bounding_box(spheres.position);
  const Vec3 &lo = box.first, &hi = box.second;  // (lambdas below capture them)
  const double cutoff = 2.0 * r_max + skin;
  // A few far-flung spheres must not blow up the grid: at most ~8 cells per sphere. Where half
  // cells would be more, cutoff-wide ones (27 searched) beat coarser half cells (125 searched).
  auto too_many_cells = [&](double width) { return ((hi - lo) / width + Vec3::Ones()).prod() > 8.0 * n + 64.0; };
  double h = 0.5 * cutoff;
  if (too_many_cells(h)) h = cutoff;
  while (too_many_cells(h)) h *= 1.5;
  int reach = 1;  // cells to search on each side of a sphere's own
  while (reach * h < cutoff) ++reach;
  const CellGrid grid(lo, hi, h);
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  const long n_cells = grid.cells();
  cell_of_.resize(n);
  cell_start_.assign(n_cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    cell_of_[i] = static_cast<int>(grid.index(grid.coords(spheres.position[i])));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (long c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) cell_items_[fill_[cell_of_[i]]++] = i;

  // The candidates in cell order, so that the search reads each cell's spheres front to back
  // instead of gathering them by index from four arrays.
  cell_spheres_.resize(n);
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
  for (int k = 0; k < n; ++k) {
    const int i = cell_items_[k];
    cell_spheres_[k] = {spheres.position[i], spheres.radius[i], i, spheres.body[i],
                        static_cast<unsigned char>(bodies.is_fixed(spheres.body[i])), spheres.walls_only[i]};
  }

  // New rows: partners j > i within the cutoff, sorted by j (the row buffers keep their
  // capacity from build to build). Searched cell by cell, so that neighbouring searches read the
  // same cells; in chunks, because the rows of a dense bed and of bodies still falling onto it
  // differ several times in work.
  std::vector<std::vector<int>>& rows = rows_;
  rows.resize(n);
  candidates_by_thread_.resize(omp_get_max_threads());
#pragma omp parallel if (n >= kMinParallelItems)
  {
    std::vector<int>& kept_candidates = candidates_by_thread_[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 64)
    for (int r = 0; r < n; ++r) {
      const CellSphere& a = cell_spheres_[r];
      const int i = a.index;
      const Eigen::Vector3i c = grid.coords(a.position);
      std::vector<int>& row = rows[r];
      // The cells along x of each (y, z) are consecutive in cell order: one run of candidates.
      const int x0 = std::max(0, c.x() - reach), x1 = std::min(nx - 1, c.x() + reach);
      const int y0 = std::max(0, c.y() - reach), y1 = std::min(ny - 1, c.y() + reach);
      const int z0 = std::max(0, c.z() - reach), z1 = std::min(nz - 1, c.z() + reach);
      int candidates = 0;
      for (int z = z0; z <= z1; ++z)
        for (int y = y0; y <= y1; ++y) {
          const long line = grid.line(y, z);
          candidates += cell_start_[line + x1 + 1] - cell_start_[line + x0];
        }
      if (static_cast<int>(kept_candidates.size()) < candidates) kept_candidates.resize(candidates);
      // Every candidate is written and kept or overwritten without a branch: its tests (index
      // order above all) are coin flips that a branch would mispredict.
      int kept = 0;
      for (int z = z0; z <= z1; ++z)
        for (int y = y0; y <= y1; ++y) {
          const long line = grid.line(y, z);
          for (int k = cell_start_[line + x0]; k < cell_start_[line + x1 + 1]; ++k) {
            const CellSphere& b = cell_spheres_[k];
            const double cut = a.radius + b.radius + skin;
            const bool take = (b.index > i) & (b.body != a.body) & !(a.fixed & b.fixed) &
                              (a.walls_only == b.walls_only) &  // media meet surfaces instead
                              ((b.position - a.position).squaredNorm() < cut * cut);
            kept_candidates[kept] = b.index;
            kept += take;
          }
        }
      row.assign(kept_candidates.begin(), kept_candidates.begin() + kept);
      std::sort(row.begin(), row.end());
    }
  }

  // Rows in spatial order: row r is sphere cell_items_[r]'s.
  const std::vector<int>& order = cell_items_;
  // The last build's spheres keep their numbers when bodies join the run (theirs come after).
  const int old_n = static_cast<int>(row_of_.size()) <= n ? static_cast<int>(row_of_.size()) : 0;
  old_row_of_.swap(row_of_);
  row_of_.resize(n);
  std::vector<int>& new_start = row_start_next_;
  new_start.assign(n + 1, 0);
  for (int r = 0; r < n; ++r) {
    row_of_[order[r]] = r;
    new_start[r + 1] = new_start[r] + static_cast<int>(rows[r].size());
  }
  std::vector<int>& new_partner = partner_next_;
  new_partner.resize(new_start[n]);
  partner_row_.resize(new_start[n]);
  std::vector<int>& new_first = first_next_;
  new_first.resize(new_start[n]);
  // Every pair's history is written below, in parallel: no serial fill first.
  std::vector<PairHistory>& new_history = history_next_;
  std::vector<PairObservation>& new_observation = observation_next_;
  new_history.resize(new_start[n]);
  new_observation.resize(new_start[n]);
  std::vector<unsigned char>& new_touching = touching_next_;
  new_touching.resize(new_start[n]);

  // Carry the history of each pair still in the list over (both lists are sorted per row).
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
  for (int r = 0; r < n; ++r) {
    const int i = order[r];
    int k_old = i < old_n ? row_start_[old_row_of_[i]] : 0;
    const int k_old_end = i < old_n ? row_start_[old_row_of_[i] + 1] : 0;
    for (int m = 0; m < static_cast<int>(rows[r].size()); ++m) {
      const int k = new_start[r] + m;
      const int j = rows[r][m];
      new_partner[k] = j;
      partner_row_[k] = row_of_[j];
      new_first[k] = i;
      while (k_old < k_old_end && partner_[k_old] < j) ++k_old;
      if (k_old < k_old_end && partner_[k_old] == j && touching_[k_old]) {
        new_history[k] = history_[k_old];
        new_observation[k] = observation_[k_old];
        new_touching[k] = 1;
      } else {
        new_history[k] = PairHistory();
        new_observation[k] = PairObservation();
        new_touching[k] = 0;
      }
    }
  }
  row_start_.swap(new_start);
  partner_.swap(new_partner);
  first_.swap(new_first);
  history_.swap(new_history);
  observation_.swap(new_observation);
  touching_.swap(new_touching);

  // Reverse index: for each row, the pairs in which its sphere is the second member, by first
  // member's index (the gather then sums them in an order that does not depend on the grid).
  reverse_start_.assign(n + 1, 0);
  for (int r : partner_row_) ++reverse_start_[r + 1];
  for (int r = 0; r < n; ++r) reverse_start_[r + 1] += reverse_start_[r];
  reverse_pair_.resize(partner_.size());
  reverse_slot_.resize(partner_.size());
  fill_.assign(reverse_start_.begin(), reverse_start_.end() - 1);
  for (int i = 0; i < n; ++i)
    for (int k = row_start_[row_of_[i]]; k < row_start_[row_of_[i] + 1]; ++k) {
      const int q = fill_[partner_row_[k]]++;
      reverse_pair_[q] = k;
      reverse_slot_[k] = q;
    }
  touching_by_slot_.resize(partner_.size());
  for (std::size_t q = 0; q < reverse_pair_.size(); ++q) touching_by_slot_[q] = touching_[reverse_pair_[q]];
}

void NeighborList::renumber(const std::vector<int>& new_of_old) {
  const int n = static_cast<int>(new_of_old.size());
  // Bodies that joined the run since the last build (a layer of a pour, a workpiece dropped in)
  // come after its spheres; the re-sort may move them, and the old spheres' pairs must follow.
  const int old_n = static_cast<int>(row_of_.size());
  if (old_n == 0 || old_n > n) return;  // never built, or for spheres since removed: no history
  struct Kept {
    int first, second, pair;
    bool turned;  // the members changed order
  };
  std::vector<Kept> kept;
  for (int i = 0; i < old_n; ++i)
    for (int k = row_start_[row_of_[i]]; k < row_start_[row_of_[i] + 1]; ++k) {
      if (!touching_[k]) continue;
      const int a = new_of_old[i], b = new_of_old[partner_[k]];
      kept.push_back({std::min(a, b), std::max(a, b), k, a > b});
    }
  std::sort(kept.begin(), kept.end(),
            [](const Kept& x, const Kept& y) { return x.first != y.first ? x.first < y.first : x.second < y.second; });
  // Row r is sphere r's and holds only its touching pairs, sorted by partner: what build() reads.
  row_of_.resize(n);
  for (int i = 0; i < n; ++i) row_of_[i] = i;
  row_start_.assign(n + 1, 0);
  for (const Kept& k : kept) ++row_start_[k.first + 1];
  for (int r = 0; r < n; ++r) row_start_[r + 1] += row_start_[r];
  partner_.resize(kept.size());
  history_next_.resize(kept.size());
  observation_next_.resize(kept.size());
  for (std::size_t m = 0; m < kept.size(); ++m) {
    partner_[m] = kept[m].second;
    history_next_[m] = history_[kept[m].pair];
    // The spring is the first member's displacement against the second's.
    if (kept[m].turned) history_next_[m].spring = -history_next_[m].spring;
    observation_next_[m] = observation_[kept[m].pair];
  }
  history_.swap(history_next_);
  observation_.swap(observation_next_);
  touching_.assign(kept.size(), 1);
  // A joined sphere was never placed in a build: it has moved too far until the next one.
  std::vector<Vec3> at(n, Vec3::Constant(std::numeric_limits<double>::infinity()));
  for (int i = 0; i < old_n; ++i) at[new_of_old[i]] = built_at_[i];
  built_at_.swap(at);
}

bool NeighborList::needs_rebuild(const SphereStore& spheres) const {
  const int n = spheres.size();
  if (static_cast<int>(built_at_.size()) != n) return true;
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(max : moved) if (n >= kMinParallelItems)
  for (int i = 0; i < n; ++i)
    if (moved_too_far(i, spheres.position[i])) moved = 1;
  return moved != 0;
}

}  // namespace vf::dem
