# Geometry of the workpieces, the force sensor and the media display meshes (SPEC sections 3, 7, 8).
# SI units: lengths in metres, masses in kg, angles in degrees. scripts/make_meshes.py turns this
# file (with the densities in config/materials.yaml) into meshes/*.stl; rerun it after a change and
# commit the regenerated files (test/test_meshes_regenerate.sh checks they match and are closed).
#
# Body frame of the workpieces and the sensor: origin at the centre of the cube (the 20 mm
# Ti-6Al-4V cube, or the sensor cube), axes along the cube edges, +z the outward normal of the
# measured face (workpieces) or of the face carrying the contact body (sensor). The centre of mass
# of the whole body is not at the origin when the body is not symmetric (variant B, the sensor's
# contact body): compute it from the mesh. Each mesh file holds one `solid <region>` block per
# surface region; the blocks together form one closed, outward-oriented surface.

workpiece:                 # SPEC 8: 20 mm Ti-6Al-4V cube with stainless steel adapters
  material: steel          # materials.yaml entry, default steel (SPEC 2: 5930 kg/m^3, tuned to 105 g)
  mass: 0.105              # kg, default 0.105 (SPEC 8: both variants weigh 105 g). The adapter
                           #   thickness along x is computed so that mesh volume * density = mass
  cube_edge: 0.020         # m, default 0.020 (SPEC 8)
  # Adapters (ours: the study shows no drawing): two solid blocks clamping the cube on its -x and
  # +x side faces, each covering the whole side face in y, from the cube's bottom face up to
  # adapter_top above the measured face. The measured face is the cube's +z face; positions across
  # it are x_w = x + cube_edge/2 = 0 .. 20 mm, running from the -x adapter to the +x adapter.
  # Regions: measured_face (the cube's +z face), channel (variant B only: the adapters' inner walls
  # above the measured face, which is the channel's floor), body (everything else).
  variant_a:               # measured face freely accessible
    adapter_top: 0.0       # m, default 0.0 (ours: adapters flush with the measured face, so nothing
                           #   stands above it; negative values put the adapter tops below it).
                           #   With the 105 g this gives adapters 12.13 mm thick: a 44.3 x 20 x 20 mm block
    mesh_file: workpiece_a.stl   # file name in meshes/, default workpiece_a.stl
  variant_b:               # measured face shielded by adapters on two opposite sides
    adapter_top: 0.010     # m, default 0.010 (SPEC 8, ours: adapters stand 10 mm above the face,
                           #   leaving a 20 mm wide, 10 mm deep channel along y, open at both ends).
                           #   With the 105 g this gives adapters 8.09 mm thick
    mesh_file: workpiece_b.stl   # file name in meshes/, default workpiece_b.stl

force_sensor:              # SPEC 7: simplified as a solid cube of the real sensor's mass
  material: sensor_steel   # materials.yaml entry, default sensor_steel (SPEC 2: 3610 kg/m^3)
  mass: 0.562              # kg, default 0.562 (SPEC 7). Cube edge = cube root of (mass / density),
                           #   53.80 mm; the proud contact body adds 0.28 g on top (0.05 %)
  contact_diameter: 0.010  # m, default 0.010 (SPEC 7), centred on the +z face
  contact_height: 0.001    # m, default 0.001 (ours): the contact body is a cylinder standing this far
                           #   proud of the +z face, so media touch it as on the real sensor; 0 makes
                           #   it a flat disc region of the face. Region contact_body = its top and
                           #   side wall; region body = the cube
  contact_segments: 64     # facets around the contact body, multiple of 4, default 64 (ours)
  mesh_file: force_sensor.stl   # file name in meshes/, default force_sensor.stl

# Display meshes of the three media shapes (SPEC 3), for plots and viewers only: contact uses the
# sphere clumps. config/media.yaml did not exist when this was written, so the true-shape dimensions
# are repeated here; keep them equal to the media definitions.
# Frame: origin at the centroid, axis along z. Angle cut (ours, convention): both ends are cut by
# parallel planes z = -length/2 + x tan(end_cut) and z = +length/2 + x tan(end_cut), i.e. inclined
# by end_cut to the cross-section and tilted about the y axis, so the side view along y is a
# parallelogram; length is measured along the axis between the cut planes' centres.
display_media:
  rs11g:                   # RS 11 G
    shape: sphere
    diameter: 0.010        # m, default 0.010 (SPEC 3, ours)
    segments: 32           # points per latitude ring, default 32 (ours)
    bands: 16              # latitude bands pole to pole, default 16 (ours)
    mesh_file: media_rs11g.stl     # file name in meshes/
  rs0715zs:                # RS 07/15 ZS
    shape: angle_cut_cylinder
    diameter: 0.007        # m, default 0.007 (SPEC 3, ours)
    length: 0.015          # m, default 0.015 (SPEC 3, ours)
    end_cut: 30.0          # deg, default 30 (SPEC 3, ours); 0 <= end_cut < 90
    segments: 32           # points around the circle, default 32 (ours)
    mesh_file: media_rs0715zs.stl  # file name in meshes/
  rs1015s:                 # RS 10/15 S
    shape: angle_cut_prism # equilateral triangle, centroid on the axis, one corner on +x, the
                           #   opposite side parallel to y: the cuts rise from that side to the corner
    edge: 0.010            # m, triangle edge, default 0.010 (SPEC 3, ours)
    length: 0.015          # m, default 0.015 (SPEC 3, ours)
    end_cut: 30.0          # deg, default 30 (SPEC 3, ours); 0 <= end_cut < 90
    mesh_file: media_rs1015s.stl   # file name in meshes/
