# Geometry of the centrifugal disc finishing machine (Rosler MPA 07.1 class), SPEC section 1.
# The study publishes no geometry: every value below is our default (SPEC "(ours)").
# SI units: lengths in metres. The rotation axis of the disc is the z axis (x = y = 0).
# scripts/make_meshes.py turns this file into the wall meshes in meshes/; rerun it after a change
# and commit the regenerated STL files (test/test_meshes_regenerate.sh checks they match).

bowl:                      # stationary cylindrical bowl wall (polyurethane-coated inside)
  inner_diameter: 0.400    # m, default 0.400 (ours: 400 mm); wall radius 0.200 m
  wall_height: 0.250       # m, default 0.250 (ours: 250 mm); wall spans z = 0 .. wall_height
  segments: 128            # facets around the circumference, default 128 (about 9.8 mm each)
  rows: 10                 # facet rows from bottom to top, default 10 (25 mm each)
  mesh_file: bowl_wall.stl # file name written into meshes/, default bowl_wall.stl

disc:                      # rotating disc at the bottom: flat centre plus toroidal rim
  diameter: 0.398          # m, default 0.398 (ours: 398 mm, 1 mm radial gap to the wall)
  rim_width: 0.060         # m, default 0.060 (ours: the rim is the outer 60 mm of the radius)
  rim_rise: 0.040          # m, default 0.040 (ours: the rim rises 40 mm); its profile is a circular
                           #   arc tangent to the flat centre at the rim's inner edge
  target_edge: 0.010       # m, default 0.010 (ours): wanted triangle edge length
  z: 0.0                   # m, default 0.0 (ours): height of the flat centre
  mesh_file: disc.stl      # file name written into meshes/, default disc.stl
