// The true solid shapes of the three media types (SPEC section 3) and their exact mass
// properties; the rigid bodies made from them. The clump of spheres that stands in for the
// solid in contacts is built in clump_builder.hpp; mass, centre of mass and inertia always
// come from the true solid, never from the spheres.
//
// Shape frame (all three shapes): the centroid of the solid is the origin, z is the long axis.
//
//  * sphere: |p| <= D/2.
//
//  * angle-cut cylinder (e.g. RS 07/15 ZS) and angle-cut triangular prism (e.g. RS 10/15 S):
//    a straight extrusion of a cross-section A (in the x-y plane, centroid at the origin)
//    along z, cut at both ends by two PARALLEL planes inclined at the end-cut angle alpha to the
//    cross-section. This is the common commercial geometry (a strand cut at an angle at equal
//    spacing): in a side view along y the body is a parallelogram. With t = tan(alpha):
//
//        solid = { p : (p.x, p.y) in A  and  |p.z - t p.x| <= L/2 }
//
//    i.e. the cut planes z = +-L/2 + x tan(alpha), with the unit normals +-(-sin alpha, 0,
//    cos alpha): they rise towards +x and contain the y direction (the convention of the display
//    meshes of scripts/make_meshes.py). In the side view the acute (60 deg for a 30 deg cut)
//    corners are top at +x and bottom at -x. The LENGTH L is measured along the axis
//    (parallel to z) between the two cut planes; because the cuts are parallel every generator
//    line (every line parallel to the axis on the surface) has this same length L. The overall
//    tip-to-tip extent along z is L + w t, with w the width of A along x (the diameter for the
//    cylinder, the triangle height for the prism). alpha = 0 gives the straight body;
//    0 <= alpha < 90 deg.
//    - cylinder: A is the disc of diameter D.
//    - prism: A is the equilateral triangle of edge a with one edge (the "base", the face the
//      strand lies on while it is cut) parallel to y at x = -a / (2 sqrt 3), and the opposite
//      apex at (a / sqrt 3, 0). The cut planes contain the direction of the base edge and rise
//      from the base towards the apex; the sharpest corners are the apex edge's top end and the
//      base face's bottom edge.
//
//    The solid is the straight extrusion A x [-L/2, L/2] sheared by z -> z + t x. A shear keeps
//    the volume (Cavalieri: V = area(A) L for every alpha) and, since A has its centroid at the
//    origin, the centre of mass stays at the origin. Its second moments follow exactly from the
//    area moments of A (see shape_mass_properties()).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "virtual_finishing/dem/bodies.hpp"
#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

enum class MediaKind { Sphere, AngleCutCylinder, AngleCutPrism };

// "sphere", "cylinder", "prism" (the words used in config/media.yaml).
const char* media_kind_name(MediaKind kind);

// The true solid, SI units (m, rad).
struct SolidShape {
  MediaKind kind = MediaKind::Sphere;
  double diameter = 0.0;  // m, sphere and cylinder
  double edge = 0.0;      // m, prism: edge of the equilateral triangle
  double length = 0.0;    // m, cylinder and prism: along the axis between the cut planes
  double end_cut = 0.0;   // rad, cylinder and prism: angle of the cut planes to the cross-section, [0, 90 deg)

  // The largest sphere that fits inside (radius, m): min(inradius of A, L cos(alpha) / 2).
  double max_inscribed_radius() const;
  // Width of the cross-section across its thinnest direction (m): D, D, or 2 x the triangle's inradius.
  double thickness() const;
  // Axis-aligned bounding box in the shape frame (m).
  void bounds(Vec3& lo, Vec3& hi) const;

  // Point tests in the shape frame.
  bool contains(const Vec3& p) const;
  // Distance from p to the boundary, positive inside (exact for inside points, because the solid
  // is convex: the minimum of the distances to the faces), negative or zero outside (there only
  // the sign is meaningful; use distance_outside() for the distance).
  double depth(const Vec3& p) const;
  // Euclidean distance from p to the solid (0 inside); exact for the sphere, by Dykstra's
  // alternating projections onto the faces (converged to 1e-12 m) otherwise.
  double distance_outside(const Vec3& p) const;
};

// Exact mass properties of the true solid per unit density (multiply by the density).
struct ShapeMassProperties {
  double volume = 0.0;                                   // m^3
  Vec3 centre_of_mass = Vec3::Zero();                    // m, shape frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();     // m^5 (kg m^2 per kg/m^3), about the COM, shape frame
  Vec3 principal_moments = Vec3::Zero();                 // m^5, in the order of the principal axes
  // Rotation from the principal frame to the shape frame: p_shape = com + R p_principal, with R's
  // columns the principal axes in shape coordinates. Right-handed; each principal axis is the
  // eigenvector closest to the shape axis with the same index (x, y, z), pointing the same way,
  // so for the straight shapes the principal frame is the shape frame itself.
  Quat principal_to_shape = Quat::Identity();
  double equivalent_diameter = 0.0;                      // m, diameter of the sphere of equal volume
};

// Analytic mass properties; principal axes by Eigen's SelfAdjointEigenSolver. The shape must be
// valid (see check_solid()).
ShapeMassProperties shape_mass_properties(const SolidShape& solid);

// Parameters of the clump of spheres (see clump_builder.hpp for the method).
struct ClumpParams {
  int sphere_count = 1;              // -, >= 1 (a sphere medium is exactly one sphere)
  double max_protrusion = 0.0;       // m, >= 0: each sphere is the inscribed sphere at its centre
                                     // grown by this much, so no point of the clump lies farther
                                     // than this outside the true solid
  double min_radius_fraction = 0.4;  // -, (0, 1]: no sphere smaller than this x max_inscribed_radius()
};

// What a media type is made of, as read from config (lengths in SI).
struct MediaShapeParams {
  std::string name;       // e.g. "RS 07/15 ZS"
  std::string source;     // where it was read, for messages: "media.yaml: media[1]" (default: "media 'name'")
  SolidShape solid;
  ClumpParams clump;

  // "source.key", the prefix of every error message about the key.
  std::string where(const std::string& key) const;
};

// A media type ready to make bodies of: the true solid's mass properties and the clump.
struct MediaShape {
  MediaShapeParams params;
  ShapeMassProperties mass;                  // per unit density
  std::vector<SphereSpec> spheres;      // the clump: offsets in the principal frame about the COM (m)
  std::vector<SphereSpec> shape_spheres;  // the same spheres in the shape frame (for display and checks)
};

// Validates the parameters and throws ConfigError naming params.where(key) for the first bad
// one. Keys: diameter_mm, edge_mm, length_mm, end_cut_deg, clump.sphere_count,
// clump.max_protrusion_mm, clump.min_radius_fraction.
void check_params(const MediaShapeParams& params);

// Validates, computes the mass properties and builds the clump (ConfigError when the
// parameters are bad or the sphere count cannot be placed, naming the key).
MediaShape make_media_shape(const MediaShapeParams& params);

// A rigid body of the media type: mass = density x V, principal inertia = density x principal
// moments, stiffness length (L in k = f_k E L, SPEC section 5) = the equivalent-volume sphere
// diameter. `position` is where the shape frame's origin goes in the world (m) and
// `orientation` turns the shape frame into the world; the body's own (principal) orientation is
// orientation x principal_to_shape, its centre of mass position + orientation x com.
BodySpec make_media_body(const MediaShape& shape, int material, double density, const Vec3& position,
                         const Quat& orientation = Quat::Identity());

// Number of bodies whose true-shape mass makes up `total_mass` (kg), rounded to the nearest
// integer (so the fill is within half a body of the target).
long media_count_for_mass(const MediaShape& shape, double density, double total_mass);

}  // namespace vf::dem
