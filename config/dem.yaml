# DEM engine settings (SPEC section 5). Every key is optional; the value shown is the default.
stiffness_factor: 1.0e-3     # f_k, -, > 0: k_i = f_k E_i L_i (1e-3 is the study's smallest stable value)
timestep: 0.0                # s, >= 0: 0 = timestep_fraction x critical (2 pi sqrt(m*/k_n)/20); larger than critical is refused
timestep_fraction: 1.0       # -, (0.001, 1]: share of the critical timestep used when timestep is 0
gravity: [0.0, 0.0, -9.81]   # m/s^2, world frame (z up, REP 103)
skin: 0.25                   # -, [0.01, 2]: neighbour-list skin as a fraction of the largest sphere diameter
max_speed: 50.0              # m/s, > 0: a faster body stops the run as unstable
max_overlap_fraction: 0.5    # -, [0.01, 1.4]: an overlap above this share of the smaller body size L stops the run.
                             #   Above 1 only a wall can press a sphere so far (its centre behind the wall's face): a
                             #   machine wall holds a sphere's contact until the run stops, up to 1.4 (the centre then
                             #   up to 1.9 r behind; a clump's spheres are held at most 2 r behind, their L is the body's)
mesh_merge_angle_deg: 15.0   # deg, [0, 60]: wall contacts of one sphere whose normals differ less are one contact
threads: 0                   # -, [0, 256]: OpenMP threads, 0 = all cores (results are identical for a fixed count)
                             #   Runs sharing the cores should split them (e.g. 1 each): a thread waiting for a
                             #   descheduled partner spins, and two 2-thread runs on 2 cores ran 7 to 9 times slower
sphere_orientation: false    # true/false, default false: turn centred spheres as they spin; a sphere's orientation acts on
                             #   nothing (off, each keeps the one it was added with, as in LIGGGHTS; the dynamics are the same)
resort_steps: 2000           # -, whole number >= 0, default 2000: steps between re-sorts of the media in memory (0: never).
                             #   A flowing bed loses the order it was added in (neighbours in memory 2 media diameters
                             #   apart at the disc's start, 20 after 3 s), which costs up to 1.27 times the time per step;
                             #   results differ from a run without re-sorting by round-off (growing as in any DEM run), not
                             #   with the skin or the thread count
loss_depth: 0.1              # m, [0, 100], default 0.1 (ours): a body that falls all of it this far below the lowest point
                             #   of the machine walls (world z) has left the machine (thrown over the bowl's rim). It is frozen
                             #   where it is, meets no other body and no wall, and is counted as lost (figure bodies_lost);
                             #   0 = never (it falls on)
fluid:                       # the process fluid as a still pool (issue 5's viscous drag; SPEC 1: the study's DEM leaves it out)
  density: 0.0               # kg/m^3, [0, 5000], default 0: no fluid; 1000 for the study's 1 % water solution.
                             #   Bodies below `level` are buoyed (rho V_submerged g) and slowed by the drag of
                             #   their volume-equivalent sphere (Schiller-Naumann) against fluid at rest
  viscosity: 1.0e-3          # Pa s, [1e-6, 10], default 1e-3 (water at 20 C)
  level: 0.0                 # m, [-10, 10], default 0: world z of the free surface (machine.yaml: the disc centre is at z = 0)
  wet_friction: 1.0          # -, [0.001, 1], default 1 (ours): friction coefficients of contacts below the level are
                             #   multiplied by this (a pair contact keeps the value of its first step)
