# Drop test (SPEC section 6): e = sqrt(h1/h0) on a steel and a polyurethane plate.
experiment: drop_test
materials: ../materials.yaml      # path, relative to this file
dem: ../dem.yaml                  # engine settings (path, relative to this file)
dem_overrides:
  timestep_fraction: 0.25         # -, finer than critical so the measured e is the law's, not the integrator's
  threads: 1                      # -, one sphere: threads would only add overhead
drop_test:
  sphere_material: ceramic        # material name from materials.yaml
  sphere_diameter: 0.010          # m (RS 11 G, SPEC section 3)
  plates: [steel, polyurethane]   # plate materials
  heights: [0.05, 0.10, 0.20]     # m, h0: gap between the sphere's lowest point and the plate
