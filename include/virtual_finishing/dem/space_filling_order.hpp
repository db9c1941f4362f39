// Order along a space-filling curve (Morton / Z-order of cells): points near in space come
// near in the order. Bodies added in this order sit near their neighbours in memory, so the
// force loops find a neighbour's data in cache instead of fetching it from memory.
#pragma once

#include <vector>

#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

// Indices of `points` sorted along the Z-order curve of cells of size `cell` (m); ties keep
// their input order, so the result is deterministic.
std::vector<int> space_filling_order(const std::vector<Vec3>& points, double cell);

}  // namespace vf::dem
