# Media types (SPEC section 3): the same ceramic, three shapes. Values marked (ours) are not in
# the study (SPEC: "ours where not stated").
#
# Each type has its TRUE solid (dimensions below; mass, centre of mass and inertia come from it,
# exactly) and a CLUMP of overlapping spheres that stands in for it in contacts (see
# include/virtual_finishing/dem/clump_builder.hpp for the method). When the file is loaded every
# clump is measured (volume error of the union of spheres against the true solid, and the largest
# two-sided distance between the clump surface and the true surface) and refused if it misses
# the `limits` stated for it.
#
# Keys of one media type (lengths in mm, angles in degrees, converted to SI in code):
#   name          text, required, unique                     e.g. "RS 07/15 ZS"
#   material      text, required: a material of materials.yaml (density and E come from there)
#   shape         sphere | cylinder | prism, required
#   diameter_mm   mm, > 0, required for sphere and cylinder
#   edge_mm       mm, > 0, required for prism: edge of the equilateral cross-section
#   length_mm     mm, > 0, required for cylinder and prism: along the axis between the two cut
#                 planes, which is the length of every generator line (the cuts are parallel)
#   end_cut_deg   deg, [0, 90), default 0: angle of both end cuts to the cross-section; the two
#                 cuts are parallel, so the side view is a parallelogram (tip-to-tip length
#                 length + width x tan(end cut)); for the prism the cut planes contain the
#                 direction of one triangle edge
#   clump:
#     sphere_count         -, whole number >= 1, required (a sphere is exactly 1)
#     max_protrusion_mm    mm, >= 0 and <= a quarter of the largest inscribed radius, default 0:
#                          each sphere may poke out of the true solid by this much
#     min_radius_fraction  -, (0, 1], default 0.4: smallest sphere radius as a share of the
#                          largest inscribed radius (small spheres reach further into the edges
#                          but overlap a larger share of their diameter under load)
#   limits:
#     max_volume_error_percent  %, > 0, required: largest |clump volume - true volume| / true volume
#     max_surface_distance_mm   mm, > 0, required: largest clump-to-true-surface distance
#
# The limits below are what the default clumps meet with some margin (measured values in the
# comments); a clump of spheres cannot reach into a sharp edge closer than about its smallest
# sphere radius, which bounds the surface distance of the cylinder and the prism.
media:
  - name: RS 11 G
    material: ceramic
    shape: sphere
    diameter_mm: 10.0            # (ours) the study says about 5 mm radius
    clump:
      sphere_count: 1            # exact: one sphere
    limits:
      max_volume_error_percent: 0.5   # measured 0.00 %
      max_surface_distance_mm: 0.01   # measured 0.000 mm

  - name: RS 07/15 ZS
    material: ceramic
    shape: cylinder
    diameter_mm: 7.0             # SPEC 3
    length_mm: 15.0              # SPEC 3
    end_cut_deg: 30.0            # (ours)
    clump:
      sphere_count: 10           # (ours)
      max_protrusion_mm: 0.25    # (ours) makes up for the volume missing in the edges
      min_radius_fraction: 0.4   # (ours) smallest sphere 1.4 mm radius
    limits:
      max_volume_error_percent: 5.0   # measured -2.4 %
      max_surface_distance_mm: 1.8    # measured 1.56 mm (the acute tips of the cut ends)

  - name: RS 10/15 S
    material: ceramic
    shape: prism
    edge_mm: 10.0                # SPEC 3
    length_mm: 15.0              # SPEC 3
    end_cut_deg: 30.0            # (ours)
    clump:
      sphere_count: 20           # (ours)
      max_protrusion_mm: 0.3     # (ours)
      min_radius_fraction: 0.4   # (ours) smallest sphere 1.15 mm radius
    limits:
      max_volume_error_percent: 20.0  # measured -16.0 % (the 60 deg edges are not filled)
      max_surface_distance_mm: 2.6    # measured 2.26 mm (the acute corners of the cut ends)
