// The clump of overlapping spheres that stands in for a media type's true solid in contacts,
// and how well it approximates the solid.
//
// Method (deterministic, no random numbers; the same parameters give the same clump):
//  * sphere: one sphere of the true diameter (the clump is exact); sphere_count must be 1.
//  * cylinder and prism: greedy placement of inscribed spheres on a voxel grid.
//    1. The solid is voxelised on a grid of spacing h = (largest inscribed radius) / 12 (the
//       cross-section's thickness / 24 for the media here) with a grid point at the
//       centroid (so the grid has the solid's mirror symmetry y -> -y); its surface is sampled
//       at spacing 2h (faces, edges and corners).
//    2. Candidate centres are every second grid point inside the solid whose inscribed radius
//       rho (the exact distance to the nearest face) is at least clump.min_radius_fraction x the
//       largest inscribed radius. A candidate's sphere has the radius rho + max_protrusion: it
//       touches the nearest face, or pokes out of the solid by max_protrusion at most.
//    3. sphere_count times: take the candidate with the best score
//          0.5 x (voxels it newly covers / voxels still uncovered)
//        + 0.5 x (reduction of sum_q d(q)^4 / its current value),
//       d(q) the distance from surface sample q to the clump so far (ties: the candidate nearest
//       the centroid); the first term fills the volume, the second reaches for the largest gaps
//       (the acute tips of the cut ends, the prism's edges). The chosen sphere is then moved to
//       the best of its 26 neighbouring grid points while that raises the score (a hill climb
//       on the full grid). Lazy evaluation: both gains only shrink as spheres are added.
//    A sphere "can be placed" only while it newly covers at least 0.1 % of the solid's volume;
//    asking for more spheres than can be placed is refused (ConfigError naming
//    clump.sphere_count and the number that can be placed).
//    In effect the first spheres lie on the centre line (the medial axis of the long body), the
//    spheres at the slanted ends are shifted towards the acute tips and shrunk to touch the cut
//    plane, and further spheres go into the prism's edges and the rims of the ends.
//  A clump of inscribed spheres cannot reach into an edge or corner closer than about its
//  smallest sphere radius: in a 60 deg edge (the prism's edges, the acute side of a 30 deg cut)
//  the gap is rho_min - protrusion, at the prism's acute corners about 2 rho_min. That, not the
//  count, bounds the surface distance; min_radius_fraction keeps spheres large enough for the
//  overlap check of the engine (overlap / sphere diameter) under the soft f_k = 1e-3 contacts.
#pragma once

#include <string>
#include <vector>

#include "virtual_finishing/dem/media_shape.hpp"

namespace vf::dem {

// Builds the clump in the shape frame (offsets relative to the shape origin). Throws ConfigError
// naming params.where("clump.sphere_count") when the count cannot be placed.
std::vector<SphereSpec> build_clump(const MediaShapeParams& params);

// How well the clump approximates the true solid.
struct ClumpQuality {
  int sphere_count = 0;
  double true_volume = 0.0;           // m^3, exact
  double clump_volume = 0.0;          // m^3, of the union of spheres (Monte Carlo)
  double volume_error = 0.0;          // -, (clump - true) / true, signed
  double volume_error_sigma = 0.0;    // -, one standard error of volume_error (Monte Carlo)
  // Largest distances between the surfaces (m):
  double true_to_clump = 0.0;         // from points of the true surface to the clump surface
  double clump_to_true = 0.0;         // from points of the clump's outer surface to the true surface
  double surface_distance = 0.0;      // max of the two (a two-sided Hausdorff distance)
  double max_protrusion = 0.0;        // farthest point of the clump outside the true solid
};

// Volume: 2^21 points drawn uniformly in the bounding box of solid and clump (mt19937_64 with a
// fixed seed, doubles formed from the raw bits, so the figures are the same on every platform);
// the error is estimated from the points that lie in one body but not the other, its standard
// error is about 0.05 % for the default media.
// Surface distance: the true surface is sampled on regular grids over every face, edges and
// corners included; the clump's outer surface (the parts of each sphere not inside another) on
// Fibonacci lattices over each sphere plus the intersection circles of overlapping spheres
// (where the deepest grooves are). Spacing thickness / 150 (about 0.04 mm for the media here).
// A true-surface point outside the clump: exact distance to the union of spheres; inside it:
// the distance along the outward face normal to where the ray leaves the clump (an upper
// bound, at most max_protrusion). A clump point inside the solid: exact depth; outside it:
// exact distance to the solid.
ClumpQuality clump_quality(const MediaShape& shape);

// One line for logs: "RS 07/15 ZS: 12 spheres, volume error -3.1 % (+-0.05), surface distance 0.84 mm ...".
std::string describe_quality(const std::string& name, const ClumpQuality& q);

}  // namespace vf::dem
