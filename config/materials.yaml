# Materials and contact parameters of the study (SPEC sections 2 and 4).
# Units: density kg/m^3, youngs_modulus Pa, poisson_ratio -. No defaults: every key is required
# except poisson_ratio (default 0.3). Every pair of the materials listed here must appear in
# `pairs` with friction (static Coulomb mu, >= 0) and restitution (e, in (0, 1]); an optional
# stiffness (N/m, > 0) replaces k_n = f_k E L for that pair (benchmark cases only). An optional
# rolling_friction (mu_r, -, [0, 1], default 0: none, as in the study's model, SPEC 5) resists the
# relative rotation of the two bodies with a constant directional torque mu_r R* F_n
# (R* = r1 r2 / (r1 + r2), r of a wall infinite), never more than stops that rotation in a step;
# it is the rolling resistance of issue 5's library (about 0.01 to 0.1 for ceramic media).
materials:
  ceramic:        # media (RS 11 G, RS 07/15 ZS, RS 10/15 S)
    density: 2520
    youngs_modulus: 77.0e9
    poisson_ratio: 0.19
  steel:          # workpiece variants A and B; density tuned to the real 105 g (SPEC 2)
    density: 5930
    youngs_modulus: 210.0e9
    poisson_ratio: 0.30
  sensor_steel:   # force sensor, simplified solid cube; density tuned to the real 562 g (SPEC 2)
    density: 3610
    youngs_modulus: 210.0e9
    poisson_ratio: 0.30
  polyurethane:   # bowl wall and disc lining
    density: 1250
    youngs_modulus: 0.1e9
    poisson_ratio: 0.45

pairs:
  # Measured in the study (SPEC section 4).
  - {materials: [ceramic, ceramic],      friction: 0.41, restitution: 0.72}
  - {materials: [ceramic, steel],        friction: 0.27, restitution: 0.95}
  - {materials: [ceramic, sensor_steel], friction: 0.27, restitution: 0.95}
  - {materials: [ceramic, polyurethane], friction: 0.93, restitution: 0.76}
  # Not measured in the study (ours): workpiece and sensor against walls and each other.
  - {materials: [steel, steel],                friction: 0.20, restitution: 0.90}
  - {materials: [steel, sensor_steel],         friction: 0.20, restitution: 0.90}
  - {materials: [sensor_steel, sensor_steel],  friction: 0.20, restitution: 0.90}
  - {materials: [steel, polyurethane],         friction: 0.60, restitution: 0.70}
  - {materials: [sensor_steel, polyurethane],  friction: 0.60, restitution: 0.70}
  - {materials: [polyurethane, polyurethane],  friction: 0.90, restitution: 0.70}
