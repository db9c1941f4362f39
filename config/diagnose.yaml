# The diagnosis (issue 5, docs/diagnosis.md): recordings against a baseline simulation. Every key
# is required; the value shown is the default. Units in the comments. Ranges are checked at start.
diagnose:
  baseline: experiments/diagnose_machine.yaml  # machine experiment of the baseline (relative to this file)
  sensor: sensor.yaml              # instrument model and contact detection (SPEC 7)
  predictor: predictor.yaml        # roughness law (SPEC 9)
  process_length_min: 120          # min, (0, 1e5]: process time of a run (SPEC 1: 120 min), for
                                   #   generated recordings; real ones state their own
  population:                      # the DEM stage, one run per setting, cached
    stiffness_factor: 0.01         # -, > 0: f_k of the DEM runs (ours). With 1.5 kg of media the
                                   #   bed is two layers deep and at f_k = 1e-3 the 562 g sensor
                                   #   presses media half their size into the disc; pulses are
                                   #   replayed at the baseline's f_k (dem.yaml)
    seed: 1                        # -, whole number: machine.seed of the tool's first DEM run
    runs: 4                        # -, whole number >= 1: DEM runs per setting (seeds seed, seed + 1,
                                   #   ...): where a tumbling sensor goes in a short run is chance, and
                                   #   the spread between runs is part of the simulation's uncertainty
    parallel_runs: 0               # -, whole number in [0, 256]: DEM runs made at once, each on cores / parallel_runs
                                   #   engine threads (0: one per core; 1: one after another on dem.yaml's threads).
                                   #   Results do not depend on it; the reduced machine's small bed keeps a second
                                   #   core no faster than one, so side by side its runs take half the time
    cache: ../results/populations  # folder for the populations ("" = none), relative to this file
    fluid_density: 1000.0          # kg/m^3, (0, 5000]: the process fluid the fluid_drag candidate fills the
                                   #   bowl with up to its level (SPEC 1: a 1 % solution in water)
  replay:                          # contact populations -> load on the contact body -> instrument
    window_s: 10.0                 # s, [0.01, 3600]: simulated length of one measurement window
                                   #   (the real ones last 30 s; rates and quantiles do not need as long)
    enduring_factor: 3.0           # -, [1, 1000]: a contact longer than this many linear impact
                                   #   durations is a lasting contact, replayed as recorded
    steps_per_impact: 60           # -, whole number in [10, 10000]: integration steps per impact
    kernel_m: 0.0025               # m, [1e-5, 0.01]: half-width of the I_c kernel across the face, an
                                   #   Epanechnikov kernel: a contact's work spreads no further (ours: a short
                                   #   run has tens of face contacts; half the 5 mm strip beside variant B's
                                   #   adapters that 10 mm spheres cannot touch, so that strip stays unmachined)
    interval_m: 0.002              # m, [1e-4, 0.02]: analysis interval of the dRa profile
    trace_band_m: 0.015            # m, [0, 0.1]: the profile comes from the face contacts within this
                                   #   central strip along y, where Ra is traced (ours: the middle 15 mm of the
                                   #   20 mm face). Media outside the open channel ends touch the face's
                                   #   edges at every x_w, which a trace across the middle never sees; 0: all
    min_face_contacts: 5           # -, [0, 1e6]: a dRa interval is compared only where the simulation's
                                   #   DEM runs together put at least this many face contacts within
                                   #   kernel_m of its positions (mean): fewer do not resolve a profile,
                                   #   only show where they landed (ours; 0 compares every interval).
                                   #   Also compared: an interval beyond kernel_m outside the span of x_w
                                   #   the face contacts cover (media do not reach it: no machining by media)
    min_reach_contacts: 50         # -, [1, 1e6]: the face contacts of all DEM runs of a setting (in the trace
                                   #   band) needed before their span says where media reach the face; fewer:
                                   #   no interval counts as out of reach (ours)
    peak_bands_n: [0.5, 1.5, 4, 10, 25]  # N, increasing, > 0: edges of the peak-force bands in which
                                   #   impulse / peak (the pulse's effective length) is compared (ours)
    impact_max_s: 0.001            # s, [1e-5, 1]: events up to this long count as impacts in those
                                   #   bands; longer ones are media pressed by the bed (ours)
    follow_up_gap_s: 0.001         # s, [0, 1]: an event starting within this of the end of the one before
                                   #   follows it (the contact body's ringing): counted in the follow-up
                                   #   share, left out of the bands, which compare primary impacts (ours)
  rank:                            # explain and model: candidates fitted by a bracketing search
    grid_points: 5                 # -, whole number in [3, 100]: coarse grid over a parameter's range
    refine_steps: 5                # -, whole number in [0, 100]: golden-section steps after it
    nuisance_steps: 6              # -, whole number in [3, 100]: evaluations to fit an ordinary parameter
                                   #   (successive parabolic interpolation)
    stiffness_scale: [0.2, 5.0]    # -, range of f_k / f_k baseline (the ordinary force parameter)
    coefficient_scale: [0.5, 2.0]  # -, range of the roughness law's coefficient / 61.315
    fit_replicates: 8              # -, whole number, a multiple of population.runs: simulation
                                   #   replicates per evaluation (replicate r from DEM run r mod runs)
    uncertainty_replicates: 8      # -, whole number, a multiple of population.runs, at least twice it:
                                   #   replicates for the simulation's uncertainty
    evidence_bic: 10.0             # -, >= 0: BIC gain over the baseline needed to name a mechanism
                                   #   (10: "very strong" on the Kass-Raftery scale)
    tie_bic: 2.0                   # -, >= 0: candidates within this of the best are equally good
    pair_top: 3                    # -, whole number: pairs are tried among this many best singles
    flow_values: 2                 # -, whole number in [0, 20]: values of a flow candidate's parameter (rolling
                                   #   resistance, fluid drag) with DEM runs of their own, evenly over its range
                                   #   beside the baseline's 0; observables in between are interpolated, and the
                                   #   value a candidate that wins is fitted at gets DEM runs too, on which it is
                                   #   scored against the baseline on its own seeds and on flow_values other sets
                                   #   (seed + k runs: another machine is another DEM realisation); it is named
                                   #   only when it beats the best of those by evidence_bic plus their range
                                   #   (the spread of one realisation's luck); it gets the DEM runs at its fitted
                                   #   value only if its interpolation beats that best by evidence_bic. Each value or
                                   #   set costs population.runs DEM runs per setting (cached).
                                   #   0: these candidates are not fitted (listed as such)
    dem_spread: true               # true / false: the chosen candidate's values also get their spread
                                   #   over the DEM realisation, a jackknife that fits it again with
                                   #   each DEM run left out (population.runs more fits; needs runs >= 3)
  locate:
    alpha: 0.05                    # -, (0, 0.5]: family-wise significance (Holm correction)
    simulation_variance_factor: 2.0  # -, [1, 100]: the simulation's variance (from its DEM runs) is
                                   #   counted this many times: recordings differ from a finite
                                   #   simulation also by model discrepancy of the same order (ours)
    replication_z: 2.0             # -, [0, 10]: a difference left after the fit is put down to physics the
                                   #   library lacks only where the fit, on each of the baseline machine's
                                   #   other sets of DEM seeds, leaves it at least this many standard errors
                                   #   the same way (ours: it was found on the tool's runs, beyond the
                                   #   Holm-corrected level; another realisation need only reproduce it)
  mechanisms:                      # the library: physical range searched for each parameter
    hertz:
      force_exponent: [1.0, 1.6]   # -, n of F_n = K s_n^n (1 linear, 1.5 Hertz)
    lubrication:
      lubrication_speed: [0.0, 0.5]  # m/s, v_c: wet restitution e (1 - v_c / v_n)
    media_wear:
      wear_rate: [0.0, 0.05]       # 1/h, mass loss per hour (issue: about 0.001 .. 0.01 1/h)
    zero_offset:
      zero_offset_n: [-0.25, 0.25] # N, offset of the load cell reading
    ringing:
      ringing_damping: [0.05, 0.9] # -, damping ratio of the contact body (sensor.yaml: 0.3)
    fluid_abrasion:
      fluid_removal: [0.0, 0.6]    # -, fraction of Ra removed by the fluid's fine particles per process
    sliding_work:
      sliding_weight: [0.0, 1.0]   # -, friction work added to each contact's W_c at this weight (1: a joule
                                   #   of sliding machines as much as a joule of pressing in)
    rolling_resistance:            # a flow candidate: its range must start at 0, the baseline's machine
      rolling_friction: [0.0, 0.1] # -, mu_r of every contact (materials.yaml; about 0.01 to 0.1 for ceramic media)
    fluid_drag:                    # a flow candidate: its range must start at 0 (no fluid)
      fluid_level_m: [0.0, 0.04]   # m, world z of the fluid's surface (the disc centre is at z = 0; the reduced
                                   #   machine's settled 1.5 kg are one layer, centres 8.6 mm high on average)
  generator:                       # vf_diagnose_generate: recordings from a hidden truth
    ra_noise: 0.03                 # -, [0, 0.5]: relative scatter of one Ra reading (ours)
    ra_resolution_um: 0.1          # um, [0, 10]: scatter floor of a reading, the stylus' resolution (ours)
    roughness_repetitions: 3       # -, whole number >= 2: workpieces measured per setting (ours)
    roughness_step_m: 0.001        # m: between Ra readings across the face (issue 5: 1 mm)
    population_seed: 100           # -, whole number: machine.seed of the truth's first DEM run; its
                                   #   seeds must not overlap the tool's (population.seed, runs)
    population_runs: 4             # -, whole number >= 1: DEM runs merged into the truth's population
                                   #   (real data come from a long process, not from one short run)
    conceal_tolerance: 0.005       # -, relative match of the headline figures after concealment
