# The reduced machine of the diagnosis (issue 5): the DEM stage that gives each setting its
# contact population (docs/diagnosis.md). Reduced from the study's 30 kg to 1.5 kg of media in
# the same bowl, so one run takes about a minute on 2 cores; the force sensor and three variant B
# workpieces run together (three faces give three times the face contacts of one). vf_diagnose sets machine.media, machine.disc_speed_rpm, machine.seed
# and the stiffness factor of the run (config/diagnose.yaml, population) per setting.
experiment: machine
materials: ../materials.yaml
dem: ../dem.yaml                      # f_k = 1e-3: the stiffness the contacts are replayed at. vf_diagnose
                                      #   runs the DEM at population.stiffness_factor (0.01); run by hand
                                      #   through vf_run, add --set dem_overrides.stiffness_factor=0.01 for
                                      #   the same machine (at 1e-3 the 562 g sensor in this small bed can
                                      #   press a sphere beyond 0.9 of its size, which stops the run)
# rolling_friction: 0.0               # -, [0, 1], optional (any experiment; default: each pair's of the
                                      #   materials file): one mu_r for every pair. vf_diagnose sets it for
                                      #   its rolling-resistance candidate, as it sets dem_overrides.fluid for fluid drag
dem_overrides:
  max_overlap_fraction: 0.9           # -, default 0.5: the disc's start (machine_sensor.yaml); kept at 0.9
                                      #   here, so that the diagnosis' populations stay those it made
output_period: 0.02                   # s, between frames
machine:
  machine: ../machine.yaml
  meshes_dir: ../../meshes
  media_file: ../media.yaml
  media: RS 11 G                      # set per setting
  media_mass: 1.5                     # kg, reduced (the study: 30)
  disc_speed_rpm: 140                 # min^-1, set per setting
  workpieces_file: ../workpieces.yaml
  workpieces:                         # dropped onto the shallow bed, not from the rim
    - {type: sensor, position: [0.10, 0.0, 0.08], rpy_deg: [90, 0, 0], collision_radius: 0.002}
    - {type: B, position: [-0.10, 0.0, 0.06], collision_radius: 0.001}
    - {type: B, position: [0.0, 0.10, 0.06], collision_radius: 0.001}
    - {type: B, position: [0.0, -0.10, 0.06], collision_radius: 0.001}
  settle_time: 0.3                    # s
  spin_up_time: 0.2                   # s, disc turning before the drop
  duration: 1.0                       # s, contacts are collected over this time after the drop
  fill_cache: ../../results/fills
  seed: 1                             # set per population (population.seed, generator.population_seed)
  layer_clearance: 0.002
  profile_bins: 10
  profile_window: 0.5
