# Roughness predictor (SPEC 8 and 9): contact work on a workpiece's surface regions -> contact
# intensity maps I_c = sum(W_c) / (dt_c A_c) [W/m^2] -> predicted roughness reduction dRa [%] and
# Ra after the run, with the x_w profile across the measured face. SI units; every key is
# optional and the value shown is the default (src: include/virtual_finishing/predict/predictor_config.hpp).
# Positions are in the workpiece body frame of config/workpieces.yaml (origin at the cube centre,
# +z the measured face's outward normal, x_w = x + cube_edge/2 = 0 .. 20 mm).
predictor:
  cell_size: 0.001           # m, (0, 0.1], default 0.001 (ours): edge of a square map cell (A_c = the
                             #   region's area inside the cell; 1 mm gives 20 x 20 cells on the 20 mm face)
  regions: [measured_face]   # mesh regions that get a map, default [measured_face]. Each must be planar
                             #   (a region whose normals differ by more than planarity_tolerance_deg is
                             #   refused: `body` and variant B's `channel`, two facing walls, cannot be mapped)
  work: loading              # loading or total, default loading (ours): which W_c of a contact counts.
                             #   loading = integral of F_n ds_n while the overlap grows (ds_n > 0: the work
                             #   the media do pressing into the surface); total = the integral over the whole
                             #   contact as SPEC 9 writes it, which for the spring-dashpot law is only the
                             #   damping loss (the spring work comes back on unloading), so it is smaller
  sliding_work_weight: 0.0   # -, [0, 100], default 0 (SPEC 9: I_c counts the normal work only): the friction
                             #   work of a contact (integral of |F_t| times the slip speed) added to W_c at this
                             #   weight, for Preston-like machining by sliding media (issue 5's library)
  model: power_law           # prediction model, default power_law (SPEC 9); no other model yet
  coefficient: 61.315        # -, > 0, default 61.315 (SPEC 9): dRa[%] = coefficient * I_c^exponent, I_c in W/m^2
  exponent: 0.153            # -, > 0, default 0.153 (SPEC 9; positive: dRa rises with I_c, some copies of
                             #   the study print a minus sign)
  ra0_um: 17.9               # um, > 0, default 17.9 (SPEC 8: Ra of the as-built LPBF surface); Ra after =
                             #   ra0_um (1 - dRa/100)
  max_dra_percent: 100.0     # %, (0, 100], default 100 (ours): dRa is capped here, since Ra cannot fall
                             #   below 0 (the power law reaches 100 % at I_c = 24.5 W/m^2). A cell with
                             #   I_c = 0 (no contact work) gets dRa = 0, Ra = ra0_um: the law runs through
                             #   the origin
  fit_intensity_min: 1.9     # W/m^2, > 0, default 1.9 (SPEC 9): the range of I_c the law was fitted on
  fit_intensity_max: 9.5     # W/m^2, >= fit_intensity_min, default 9.5 (SPEC 9). Outside it dRa is still
                             #   computed (extrapolated) but flagged: fit_range below/above in the profile CSV
  profile_region: measured_face  # one of regions, default measured_face: the region whose x_w profile is
                             #   written (columns along the body x axis)
  plane_tolerance: 0.005     # m, > 0, default 0.005 (ours): how far a contact point may lie from the region's
                             #   cells (along the normal, or in the plane just beyond its edge) and still count;
                             #   at f_k = 1e-3 media sink 20-35 % of their size into soft walls (SPEC 5)
  planarity_tolerance_deg: 1.0   # deg, (0, 10], default 1 (ours): how much the normals of a mapped region
                             #   may differ from their mean
