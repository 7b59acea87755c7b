# The lab air heater (seed §1.4, ch. 3-4) on the simulated HAL: 0.25 s loop,
# thermocouple in degC, heater voltage 0-5 V.
profile: air_heater_sim

loop:
  period_s: 0.25
  measured_channel: air_temp_degc
  actuator_channel: heater_v

hal:
  driver: sim
  sim:
    preset: air_heater       # tau 30 s, 6 degC/V above 20 degC ambient, power-electronics LUT (§4.2.3)
    seed: 1
    sensor:
      white_sigma_raw: 0.00205   # 0.05 degC at 0.041 mV/degC

reference:
  program: {kind: square, offset: 35, amplitude: 5, period_s: 400}   # 30 <-> 40 degC, 200 s each
  prefilter_time_constant_s: 0

# Robust CMRAC-RLS of first order with an offset parameter (the ambient): the
# tuned heater settings of tests/control/first_order/first_order_configs.hpp with
# the multi-tick error model (adaptation_period_ticks 10 = 2.5 s) against the sensor
# noise (docs/control_first_order.md §6.3), RLS with directional forgetting 0.999,
# and a 30 s reference model. 3600 s run (seed 1): RMS e_c 0.133 degC after the
# warm-up (a 20 s model: 0.177; the PI below with its 15 s model: 1.34). CMRAC-RIV
# (external instruments) needs `bootstrap_ls_updates: 20` here, or it freezes after
# its first update (docs/identification.md, RIV); with it: 0.127. The PI baseline's keys differ, so
# `--set controller.type=pi` is not enough; to run the PI, replace this block with:
#   controller:
#     type: pi
#     lambda_tuning: {plant_gain: 6, time_constant_s: 30, lambda_s: 15}
#     reference_model: {order: 1, time_constant_s: 15}
controller:
  type: cmrac
  order: 1
  offset: true
  form: robust
  reference_model: {order: 1, time_constant_s: 30}    # the plant's own time constant (tests: 20 s)
  plant: {gain_sign: 1, gain_abs_min: 0.01, gain_abs_max: 0.2}   # degC/V per tick (true ~0.05)
  scaling: {output_min: 20, output_max: 50, input_min: 0, input_max: 5}
  theta0: [0, 0.1, 0]                                   # cold start: 0.1 V per degC of reference
  identifier:
    kind: rls
    forgetting: directional
    lambda: 0.999
    theta0: [0.9, 0.1, 0]                               # [-a_p, b_p, c]
    p0: {diagonal: [1.0e6, 1.0e6, 1.0e6]}
  robust:
    gamma: 30                                           # half of the bound 2 / |b_p|max,pu = 60
    adaptation_period_ticks: 10
    bounds:
      lower: [-5, 0.001, -50]
      upper: [5, 5, 50]
  gamma_indirect: 0.1
  indirect_warmup_updates: 20

output:
  min: 0
  max: 5
  rate_limit_per_s: 1

# The supervisor (docs/supervisor.md): the defaults, with the tracking band
# and the latch-up error narrowed to the 30-40 degC working range (fractions
# of the thermocouple's 200 degC span: 5 degC and 2 degC).
supervisor:
  arm: auto
  control_tracking: {band_fraction: 0.025}
  control_latch: {min_error_fraction: 0.01}

log:
  decimation: 1

summary:
  warmup_s: 100
