# Inclined plane (SPEC section 6): mu = tan(alpha) at the onset of sliding, for two loads.
experiment: incline
materials: ../materials.yaml
dem: ../dem.yaml
dem_overrides:
  timestep_fraction: 0.5          # -, share of the critical timestep
  threads: 1
incline:
  sample_material: ceramic        # material of the glued samples
  sample_diameter: 0.010          # m
  sample_spacing: 0.030           # m, side of the triangle of samples on each tray (default none)
  tray_mass: 0.020                # kg, tray without samples and load (ours; default 0.02)
  counterparts: [ceramic, steel, polyurethane]  # sample material: lower tray of samples; others: a plate
  loads: [0.0, 0.2]               # kg, masses added to the upper tray
  tilt_rate_deg_s: 2.0            # deg/s, tilting speed of the plane
  onset_speed: 1.0e-3             # m/s, sliding speed that marks the onset (default 1e-3)
