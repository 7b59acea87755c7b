# The seed's water brake (§3.1.4) at 1 ms on the simulated HAL, under the robust
# CMRAC-2 tuned in tests/control/second_order/water_brake_configs.hpp
# (docs/control_second_order.md): load cell 0-5000 Nm on 0-10 V, 0.2 % FS white
# noise (the preset's), valve 0-10 V. Torque staircase 1000-4000 Nm, 2 s per level,
# up and down for 60 s, through a 0.25 s prefilter.
# This file: water_brake_sim.yaml with the plant gain doubled at 30 s (seed §4.1.1).
# The same from the base profile:
#   cmracd --config config/profiles/water_brake_sim.yaml \
#          --set 'hal.sim.schedule=[{time_s: 30, parameter: gain_scale, value: 2}]' 
profile: water_brake_sim_gain_change

loop:
  period_s: 0.001
  measured_channel: torque_nm
  actuator_channel: valve_cmd_v

hal:
  driver: sim
  sim:
    preset: water_brake_arx   # the seed's ARX model at 1 ms; sensor white 0.02 V = 10 Nm (0.2 % FS)
    seed: 1
    estop: {}      # e-stop input "estop" (1 released, 0 pressed; the fault `estop` presses it)
    watchdog: {}   # hardware-watchdog output "watchdog" (its toggles are counted by the sim)
    schedule:
      - {time_s: 30, parameter: gain_scale, value: 2}   # B doubles at 30 s

reference:
  program:
    kind: staircase
    period_s: 2               # dwell per level
    levels: [1000, 2000, 3000, 4000, 3000, 2000,
             1000, 2000, 3000, 4000, 3000, 2000,
             1000, 2000, 3000, 4000, 3000, 2000,
             1000, 2000, 3000, 4000, 3000, 2000,
             1000, 2000, 3000, 4000, 3000, 2000]
  prefilter_time_constant_s: 0.25

controller:
  type: cmrac
  order: 2
  form: robust
  # The plant's own fast pole 0.70 and a dominant pole exp(-1 ms / 0.1 s); unity DC gain.
  reference_model: {order: 2, poles: [0.70, 0.990049833749168], b_m0: 0}
  scaling: {output_min: 0, output_max: 5000, input_min: 0, input_max: 10}
  k_p_sign: 1
  start_at_certainty_equivalence: true   # theta(0) = theta* of identifier.theta0
  identifier:
    kind: rls
    forgetting: directional
    lambda: 0.95              # per 20-ms adaptation block: memory ~0.4 s
    # The nominal per-unit ARX model [-a_p1, -a_p2, k_p, k_p b_p0] (B / 500 over 0-5000 Nm, 0-10 V).
    theta0: [1.699, -0.6996, 0.003194, -0.002584]
    p0:
      structured_prior: {equation_noise_sigma: 3.0e-4}   # ~3 sigma_v / M, sigma_v = 0.2 % FS, M = 20
  robust:
    gamma: 0.4
    rho_min: 0.05
    rho_max: 4                # gamma * rho_max = 1.6 < 2
    bounds:
      lower: [0.05, -2, -50, -50]
      upper: [20, 2, 50, 50]
    adaptation_decimation: 20
  gamma_indirect: 0.05

output:
  min: 0
  max: 10

# The supervisor (docs/supervisor.md): its defaults, plus the bench's e-stop
# input and hardware-watchdog output (the sim's digital channels, above).
supervisor:
  arm: auto
  estop: {channel: estop}
  watchdog: {channel: watchdog}

log:
  decimation: 10

summary:
  warmup_s: 2
