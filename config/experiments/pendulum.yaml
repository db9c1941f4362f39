# Double pendulum (SPEC section 6): e = (sqrt(h2) - sqrt(h1)) / sqrt(h0).
experiment: pendulum
materials: ../materials.yaml
dem: ../dem.yaml
dem_overrides:
  timestep_fraction: 0.25
  threads: 1
pendulum:
  pairs: [[ceramic, ceramic], [ceramic, steel], [ceramic, polyurethane]]  # [sphere 1, sphere 2] materials
  sphere_diameter: 0.010          # m, both spheres
  string_length: 0.300            # m, pivot to sphere centre
  h0: 0.020                       # m, sphere 1 raised by this height
