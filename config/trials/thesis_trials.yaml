# The thesis's control trials as cmracd runs (seed Table 4.11 for the heat
# exchanger; chapter 5, Tables 5.2-5.6, for the water brake), run by
# `bash scripts/trials.sh`, which writes docs/results.md and its figures.
#
# Every trial is one run of the built cmracd on a shipped sim profile with
# --set overrides: a bench x a reference x a controller, with and without a dead
# zone. Keys below `set:` are profile key paths; their values are YAML (written
# to --set as JSON, which is YAML). Nothing here reaches the plant's truth: the
# controllers get what the profiles give them.
#
#   benches.<b>.profile, duration_s   the base profile and the run length
#   benches.<b>.references.<r>        label, optional profile (replaces the base), set,
#                                     optional late_from_s (a second RMS window, from the log)
#   benches.<b>.controllers[]         id, label, form (robust | seed), set,
#                                     dead_zone (a `set` that adds the dead zone; absent: no dead-zone trial)
#   benches.<b>.pi                    the PI baseline: a grid of gains, each run on every reference
#   benches.<b>.figures               trial ids that get a figure in docs/results.md

benches:
  heater:
    title: Air heater (heat exchanger), 0.25 s loop, 0.05 degC sensor noise
    profile: config/profiles/air_heater_sim.yaml
    duration_s: 3600
    units: degC
    references:
      constant:
        label: "square 30 <-> 40 degC, 400 s period (the profile's)"
        set: {}
      changing:
        label: "square of changing amplitude: steps of 5, 10 and 15 degC between 30 and 45 degC"
        set:
          reference.program: {kind: staircase, period_s: 200,
                              levels: [40, 30, 45, 30, 35, 45, 30, 40, 35, 45, 30, 40, 30, 45, 35, 40, 30, 35]}
    controllers:
      # --- robust forms (the product's): per unit, D = 10-tick error model, projection ---
      - id: mrac
        label: MRAC
        form: robust
        set:
          controller:
            type: mrac
            order: 1
            offset: true
            form: robust
            reference_model: {order: 1, time_constant_s: 30}
            plant: {gain_sign: 1, gain_abs_min: 0.01, gain_abs_max: 0.2}
            scaling: {output_min: 20, output_max: 50, input_min: 0, input_max: 5}
            theta0: [0, 0.1, 0]
            robust:
              gamma: 30
              adaptation_period_ticks: 10
              bounds: {lower: [-5, 0.001, -50], upper: [5, 5, 50]}
        dead_zone: {controller.robust.dead_zone: {absolute: 0.001}}
      - id: cmrac_rls
        label: CMRAC-RLS (the profile's default)
        form: robust
        set: {}
        dead_zone: {controller.robust.dead_zone: {absolute: 0.001}}
      - id: cmrac_riv
        label: CMRAC-RIV
        form: robust
        set:
          controller.identifier: {kind: riv, theta0: [0.9, 0.1, 0], p0: {diagonal: [1.0e+6, 1.0e+6, 1.0e+6]},
                                  bootstrap_ls_updates: 20, instruments: external}
        dead_zone: {controller.robust.dead_zone: {absolute: 0.001}}
      - id: cmrac_sl
        label: CMRAC-SL
        form: robust
        set:
          controller.identifier: {kind: sl, theta0: [0.9, 0.1, 0], sl: {alpha: 1, beta: 1}}
        dead_zone: {controller.robust.dead_zone: {absolute: 0.001}}
      # --- seed forms: the thesis's equations in raw units, its own tunings, no offset
      # parameter (its heater model had none); reference model 20 s (§4.2) ---
      - id: seed_mrac
        label: MRAC, seed form (Table B.6, gamma 1e-4)
        form: seed
        set:
          controller:
            type: mrac
            order: 1
            offset: false
            form: seed
            reference_model: {order: 1, time_constant_s: 20}
            theta0: [0, 0.1]
            seed: {gamma: 1.0e-4}
        dead_zone: {controller.seed.dead_zone: 1.0}     # Tables 4.18 / 4.19: Delta = 1 degC on |e_c|
      - id: seed_cmrac_rls
        label: CMRAC-RLS, seed form (Table 4.17)
        form: seed
        set:
          controller: &seed_heater_cmrac
            type: cmrac
            order: 1
            offset: false
            form: seed
            reference_model: {order: 1, time_constant_s: 20}
            theta0: [0, 0.1]
            identifier: {kind: rls, forgetting: directional, lambda: 0.99, theta0: [1, 1], p0: {diagonal: [1000, 1000]}}
            seed: {gamma: 1.0e-4}
        dead_zone: {controller.seed.dead_zone: 1.0}
      - id: seed_cmrac_riv
        label: CMRAC-RIV, seed form (Table B.7)
        form: seed
        set:
          controller:
            <<: *seed_heater_cmrac
            identifier: {kind: riv, forgetting: exponential, lambda: 0.99, theta0: [1, 1], p0: {diagonal: [1000, 1000]},
                         instruments: auxiliary_estimates}
        dead_zone: {controller.seed.dead_zone: 1.0}
      - id: seed_cmrac_sl
        label: CMRAC-SL, seed form (Table B.8)
        form: seed
        set:
          controller:
            <<: *seed_heater_cmrac
            identifier: {kind: sl, theta0: [1, 1], sl: {alpha: 1, beta: 1}}
        dead_zone: {controller.seed.dead_zone: 1.0}
    pi:
      # lambda-tuned PI from the first-order model (6 degC/V, 30 s), tracking the
      # same 30 s reference model as the adaptive laws; lambda from aggressive to slow.
      template:
        controller:
          type: pi
          lambda_tuning: {plant_gain: 6, time_constant_s: 30, lambda_s: "{lambda_s}"}
          tracking_time_s: 30
          reference_model: {order: 1, time_constant_s: 30}
      grid: {lambda_s: [2, 3, 5, 8, 12, 20, 30]}
    figures: [cmrac_rls.changing, cmrac_riv.changing, mrac.changing, cmrac_sl.changing, pi_best.changing,
              seed_cmrac_rls.changing, seed_mrac.constant_dz]

  water_brake:
    title: Water brake (seed §3.1.4 model), 1 ms loop, 0.2 % FS (10 Nm) sensor noise
    profile: config/profiles/water_brake_sim.yaml
    duration_s: 60
    units: Nm
    full_scale: 5000
    references:
      constant:
        label: "square 2000 <-> 3000 Nm, 4 s period, 0.25 s prefilter"
        set:
          reference.program: {kind: square, offset: 2500, amplitude: 500, period_s: 4}
      changing:
        label: "staircase 1000-4000 Nm, 2 s per level (the profile's)"
        set: {}
      gain_change:
        label: "the staircase with the plant gain doubling at 30 s (water_brake_sim_gain_change.yaml)"
        profile: config/profiles/water_brake_sim_gain_change.yaml
        late_from_s: 40           # also reported: e_c from 10 s after the change
        set: {}
      gain_drift:
        label: "the staircase with the plant gain drifting from 1 to 2 between 20 and 50 s (30 steps of 3.3 %)"
        late_from_s: 50
        set:
          hal.sim.schedule: [
                          {time_s: 20, parameter: gain_scale, value: 1.0333}, {time_s: 21, parameter: gain_scale, value: 1.0667}, {time_s: 22, parameter: gain_scale, value: 1.1000},
                          {time_s: 23, parameter: gain_scale, value: 1.1333}, {time_s: 24, parameter: gain_scale, value: 1.1667}, {time_s: 25, parameter: gain_scale, value: 1.2000},
                          {time_s: 26, parameter: gain_scale, value: 1.2333}, {time_s: 27, parameter: gain_scale, value: 1.2667}, {time_s: 28, parameter: gain_scale, value: 1.3000},
                          {time_s: 29, parameter: gain_scale, value: 1.3333}, {time_s: 30, parameter: gain_scale, value: 1.3667}, {time_s: 31, parameter: gain_scale, value: 1.4000},
                          {time_s: 32, parameter: gain_scale, value: 1.4333}, {time_s: 33, parameter: gain_scale, value: 1.4667}, {time_s: 34, parameter: gain_scale, value: 1.5000},
                          {time_s: 35, parameter: gain_scale, value: 1.5333}, {time_s: 36, parameter: gain_scale, value: 1.5667}, {time_s: 37, parameter: gain_scale, value: 1.6000},
                          {time_s: 38, parameter: gain_scale, value: 1.6333}, {time_s: 39, parameter: gain_scale, value: 1.6667}, {time_s: 40, parameter: gain_scale, value: 1.7000},
                          {time_s: 41, parameter: gain_scale, value: 1.7333}, {time_s: 42, parameter: gain_scale, value: 1.7667}, {time_s: 43, parameter: gain_scale, value: 1.8000},
                          {time_s: 44, parameter: gain_scale, value: 1.8333}, {time_s: 45, parameter: gain_scale, value: 1.8667}, {time_s: 46, parameter: gain_scale, value: 1.9000},
                          {time_s: 47, parameter: gain_scale, value: 1.9333}, {time_s: 48, parameter: gain_scale, value: 1.9667}, {time_s: 49, parameter: gain_scale, value: 2.0000}]
    controllers:
      - id: mrac
        label: MRAC-2
        form: robust
        set:
          controller:
            type: mrac
            order: 2
            form: robust
            reference_model: {order: 2, poles: [0.70, 0.990049833749168], b_m0: 0}
            scaling: {output_min: 0, output_max: 5000, input_min: 0, input_max: 10}
            plant: {gain_sign: 1}
            # theta* of the nominal per-unit model (what the CMRAC's certainty-equivalence start gives)
            theta0: [0.934580424, 0.809016907, 2.05545284, -2.80218104]
            rho0: 0.532333333      # k_p / k_m of the nominal model
            gamma_rho: 0.4
            robust:
              gamma: 0.4
              rho_min: 0.05
              rho_max: 4
              bounds: {lower: [0.05, -2, -50, -50], upper: [20, 2, 50, 50]}
              adaptation_period_ticks: 20
        dead_zone: {controller.robust.dead_zone: {absolute: 0.001}}
      - id: cmrac_rls
        label: CMRAC-2 RLS (the profile's default)
        form: robust
        set: {}
        dead_zone: {controller.robust.dead_zone: {absolute: 0.001}}
      - id: cmrac_riv
        label: CMRAC-2 RIV
        form: robust
        set:
          controller.identifier: {kind: riv, forgetting: exponential, lambda: 0.999, instruments: external,
                                  theta0: [1.699, -0.6996, 0.003194, -0.002584],
                                  p0: {structured_prior: {equation_noise_sigma: 3.0e-4}}}
        dead_zone: {controller.robust.dead_zone: {absolute: 0.001}}
      - id: cmrac_sl
        label: CMRAC-2 SL
        form: robust
        set:
          controller.identifier: {kind: sl, theta0: [1.699, -0.6996, 0.003194, -0.002584]}
        dead_zone: {controller.robust.dead_zone: {absolute: 0.001}}
      # --- seed forms: raw Nm and V, per tick, the thesis's gains ---
      - id: seed_mrac_sim
        label: MRAC-2, seed form (Table 5.5, gamma 1e-4)
        form: seed
        set:
          controller: &seed_brake_mrac
            type: mrac
            order: 2
            form: seed
            reference_model: {order: 2, poles: [0.70, 0.990049833749168], b_m0: 0}
            # theta* in raw units (V/Nm): the per-unit one with k, theta2, theta0 divided by 500
            theta0: [0.001869160848, 0.809016907, 0.00411090568, -0.00560436208]
            seed: {gamma: 1.0e-4}
      - id: seed_mrac_bench
        label: MRAC-2, seed form (Table 5.6, gamma 1e-6)
        form: seed
        set:
          controller:
            <<: *seed_brake_mrac
            seed: {gamma: 1.0e-6}
        dead_zone: {controller.seed.dead_zone: 50}    # §5.2.2 used a dead zone; its size is not given: 1 % FS
      - id: seed_cmrac_sl
        label: CMRAC-2 SL, seed form (Table 5.3, gamma 1e-6)
        form: seed
        set:
          controller: &seed_brake_cmrac
            type: cmrac
            order: 2
            form: seed
            reference_model: {order: 2, poles: [0.70, 0.990049833749168], b_m0: 0}
            start_at_certainty_equivalence: true
            identifier: {kind: sl, theta0: [1.699, -0.6996, 1.597, -1.292], sl: {alpha: 1, beta: 1}}
            seed: {gamma: 1.0e-6}
      - id: seed_cmrac_rls
        label: CMRAC-2 RLS, seed form (Table 5.2, lambda 1, P0 100 I)
        form: seed
        set:
          controller:
            <<: *seed_brake_cmrac
            identifier: {kind: rls, forgetting: none, theta0: [1.699, -0.6996, 1.597, -1.292], p0: {diagonal: [100, 100, 100, 100]}}
    pi:
      # PI in V/Nm and V/(Nm s) with back-calculation (T_t = T_i), tracking the
      # same second-order reference model as the adaptive laws.
      template:
        controller:
          type: pi
          kp: "{kp}"
          ki_per_s: "{kp} / {ti}"
          tracking_time_s: "{ti}"
          reference_model: {order: 2, poles: [0.70, 0.990049833749168], b_m0: 0}
      grid: {kp: [0.0025, 0.005, 0.01, 0.02, 0.04, 0.08], ti: [0.05, 0.1, 0.25, 0.5]}
    figures: [cmrac_rls.gain_change, mrac.gain_change, cmrac_riv.gain_change, pi_best.gain_change,
              cmrac_rls.gain_drift, pi_best.gain_drift,
              pi_activity.gain_change, seed_mrac_sim.changing, seed_cmrac_sl.changing, seed_cmrac_rls.changing]
