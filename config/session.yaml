# Parameters of the session nodes (launch/*.launch load this file; vf_run reads the same keys,
# so the offline runner and a live session give the same messages). Periods are simulated time.
dem_simulator:
  clock_period: 0.001     # s, (0, 1], default 0.001: between /clock messages
  media_period: 0.02      # s, (0, 10], default 0.02: between /dem/media states and /tf (50 Hz)
  contact_slice: 0.01     # s, (0, 10], default 0.01: batches of /dem/contacts and /dem/surface_load
  subscriber_wait: 10.0   # s of wall time, default 10: wait at the start for the sensor and predictor nodes
  linger: 2.0             # s of wall time, default 2: after the run, before the node ends the session
  start_paused: false     # default false: wait for ~pause false or ~step before the first step
force_sensor:
  sensor_frame: sensor    # tf frame of the sensor piece whose load is measured, default sensor
roughness_predictor:
  publish_period: 0.1     # s, (0, 1000], default 0.1: between /predictor/maps and profile CSV updates
session_markers:
  contact_force_scale: 2.0  # N, default 2: peak normal force shown red on the contact markers
  sensor_threshold: 0.3     # N, default 0.3 (SPEC 7, as in config/sensor.yaml): sensor text turns red above
  # mesh_root: set by the launch files to the package folder: where meshes of a bag recorded
  #   elsewhere are looked for (as meshes/<file name>)
