# Machine run (issue 3): 30 kg of one media type, disc at n_d, the force sensor dropped in.
# Long: a 30 kg fill takes several minutes on 2 cores the first time; it is saved under
# fill_cache and reused by every later run with the same media, mass, meshes, seed and physics
# of the pour (clump, materials, f_k, timestep, settling: fill_cache_key in machine_setup.hpp).
experiment: machine
materials: ../materials.yaml
dem: ../dem.yaml
dem_overrides:
  # -, default 0.5: the disc starts at full speed, and in that instant the soft polyurethane
  # (f_k = 1e-3) lets a few media at the steep part of the rim sink past half their size
  # (seen with 30 kg of RS 11 G); they come back out, so the run is allowed to go on. The sensor
  # can press one further, near or past its size (0.91 L with 11.9 N at 160 min^-1 after 5.9 s in
  # 30 kg): the walls hold a medium out up to the limit (dem.yaml), and the run stops there
  # rather than let it through, keeping its results (README, issue 3).
  max_overlap_fraction: 1.3
output_period: 0.02                   # s, between recorded frames (default 0.02)
machine:
  machine: ../machine.yaml            # bowl and disc geometry (their mesh_file names)
  meshes_dir: ../../meshes            # folder of the STL files
  media_file: ../media.yaml           # media types
  media: RS 11 G                      # name of a media type in media_file
  media_mass: 30.0                    # kg, (0.001, 100], default 30 (SPEC 1)
  disc_speed_rpm: 140                 # min^-1, [0, 400], default 140 (SPEC 1: 120, 140, 160)
  workpieces_file: ../workpieces.yaml # workpiece and sensor geometry
  workpieces:                         # dropped in after spin_up_time; position (m) of the cube centre,
                                      # rpy_deg (deg) turns the body frame (+z = the contact body / measured face)
    # The contact body faces upstream (-y at x > 0): dropped face-up it sees no media until the
    # sensor first tumbles, which takes longer than a short run.
    - {type: sensor, position: [0.10, 0.0, 0.22], rpy_deg: [90, 0, 0], collision_radius: 0.002}
  settle_time: 0.5                    # s, [0, 100], default 0.5: disc at rest after the last layer
  spin_up_time: 1.0                   # s, [0, 100], default 1.0: disc turning before the drop
  duration: 2.0                       # s, [0, 1000], default 1.0: after the drop
  fill_cache: ../../results/fills     # folder for settled fills (default: none, never saved)
  seed: 1                             # -, default 1: lattice jitter and orientations of the fill
  layer_clearance: 0.002              # m, [0, 0.1], default 0.002: gap between poured bodies
  pour_layers: 10                     # -, [1, 50], default 1: layers released together while pouring;
                                      # more pour a large fill faster (each falls further, up to k + 1 layer spacings)
  profile_bins: 10                    # -, [1, 200], default 10: radial bins of flow_profile.csv
  profile_window: 0.5                 # s, default 0.5: time at the end averaged in flow_profile.csv
                                      # (a run stopped early: the last whole window before the stop)
  progress_period: 0.5                # s, [0.001, 1000], default 1: simulated time between progress lines after
                                      # the disc starts (each gives the computation the last period cost)
