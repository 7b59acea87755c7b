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
  plant: {gain_sign: 1}
  start_at_certainty_equivalence: true   # theta(0) = theta* of identifier.theta0
  identifier:
    kind: rls
    forgetting: directional
    lambda: 0.95              # per 20-ms adaptation block: memory ~0.4 s
    # theta0, p0: identified, not the sim's true model (issue 10, item 7; docs/identification.md,
    # "Commissioning a profile's prior"); regenerate with scripts/identify.sh profile-prior.
    # [-a_p1, -a_p2, k_p, k_p b_p0] per unit over 0-5000 Nm, 0-10 V. Identified on the record's
    # 1-ms regression (--decimation 1): the identifier's 20-ms block means fit the same 1-ms ARX
    # (y = phi^T theta holds for means), but they smear the 3 ms mode: --decimation 20 put the fast
    # pole at 0.730 (the sim's 0.700), the certainty-equivalence feedback gains at ~11 (not ~2) and
    # the valve's RMS step at 0.30 V per tick (0.07 V from this prior).
    # s_e = 3e-4 is the loop's update noise (~3 sigma_v / M, sigma_v = 0.2 % FS, M = 20), not the
    # record's: that quiet record (6e-6) would give a prior 2500 times looser. --pole-sigma 3e-5, not the
    # tool's 0.01: with this identifier a looser pole prior lets the gain doubling be absorbed by
    # the poles (measured from 40 s of the doubling, true RMS error: 1.19 Nm here (1.45 with --decimation 20), 4.8 at 1e-4,
    # 19 at 1e-3, 27 at 0.01; docs/identification.md).
    # From data/water_brake_prbs.csv by
    #   cmracd-ident --profile-prior --output-range 0,5000 --input-range 0,10 --decimation 1 --equation-noise-sigma 3e-4 --pole-sigma 3e-5 data/water_brake_prbs.csv
    # Batch LS on 7998 means of 1 ticks (8000 samples), per unit y / 5000, u / 10: poles 0.9979911285, 0.7007404165, DC gain 1.016167002 (per unit); residual of one update 5.994355076e-06.
    # sd from the data: 0.001136492588, 0.001133227049, 1.004272315e-06, 3.310429503e-06; floor (docs/identification.md): gain x(1 +- 1), each pole +- 3e-05.
    # P0 = (C_data + C_floor) / s_e^2, s_e = 0.0003 (given).
    theta0: [1.698731545, -0.699332719, 0.003193469165, -0.00258257593]
    p0:
      matrix: [14.37128237, -14.3270297, -0.002074658169, -0.03987919114,
               -14.3270297, 14.28379863, 0.002065131691, 0.0397609862,
               -0.002074658169, 0.002065131691, 113.3138481, -91.63751929,
               -0.03987919114, 0.0397609862, -91.63751929, 74.10788228]
  robust:
    gamma: 0.4
    rho_min: 0.05
    rho_max: 4                # gamma * rho_max = 1.6 < 2
    bounds:
      lower: [0.05, -2, -50, -50]
      upper: [20, 2, 50, 50]
    adaptation_period_ticks: 20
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
