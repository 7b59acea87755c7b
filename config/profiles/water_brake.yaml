# The water brake (seed §1.3, §3.1.4) at 1 ms on real hardware: a CANopen-style analogue I/O
# module on can0 (node 1) reads the load-cell amplifier and drives the E/P valve.
#
# Everything below except hal: is a copy of water_brake_sim.yaml, so that the controller tuned in
# simulation is the one that runs on the bench. KEEP controller:, loop:, reference:, output:, log:
# and summary: THE SAME AS water_brake_sim.yaml when either changes (tests/config checks it).
# The channel names and scalings are the sim preset's (hal/sim/bench_presets.cpp), so the loop sees
# the same engineering units on both HALs.
#
# Bus: 1 Mbit/s; the module sends TPDO1 (0x181) every 1 ms (event timer) and takes RPDO1 (0x201).
# One 8-byte frame is about 0.13 ms of bus time: two frames per 1 ms tick use about a quarter of it.
# Without CAN in the kernel, or without can0, the run exits 1 and says which step failed;
# --check-config needs no bus.

profile: water_brake

loop:
  period_s: 0.001
  measured_channel: torque_nm
  actuator_channel: valve_cmd_v

hal:
  driver: socketcan
  socketcan:
    interface: can0
    max_frames_per_tick: 64     # a burst after a bus hiccup is drained over a few ticks, never waited for
    inputs:
      # Load-cell amplifier 0-10 V = 0-5000 Nm on analogue input 1: TPDO1 bytes 0-1, signed 16 bit,
      # 1 mV per count (the module reads -10..+10 V, so a little below zero is still a number).
      - name: torque_nm
        scaling: {kind: load_cell_0_10v, full_scale_nm: 5000, tolerance_raw: 0.1}   # 0.1 V = 50 Nm of noise
        stale_timeout_s: 0.005  # a missing frame is held (stale) for up to 5 ms, then the channel is a fault
        frame: {id: 0x181, dlc: 8, start_byte: 0, length: 2, endian: little, signed: true,
                counts_to_raw: {factor: 0.001, offset: 0}}
    outputs:
      # E/P valve command 0-10 V (= 0-100 % valve opening) on analogue output 1: RPDO1 bytes 0-1,
      # unsigned 16 bit, 1 mV per count. The channel stays in volts (valve_cmd_v) because the
      # controller, output: limits and the sim profile all work in volts.
      # Safe value 0 V: the fill (inlet) valve closed, so the brake drains to minimum fill and
      # absorbs almost no torque: a water brake's safe state is empty, never full (a full brake
      # can stall or overspeed-trip the engine when the loop stops). If your valve acts on the
      # drain side instead (open = empty), the safe value is the one that opens it fully.
      - name: valve_cmd_v
        scaling: {kind: volts, min_v: 0, max_v: 10}
        safe_value: 0
        frame: {id: 0x201, dlc: 2, start_byte: 0, length: 2, endian: little, signed: false,
                counts_to_raw: {factor: 0.001, offset: 0}}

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

# The supervisor (docs/supervisor.md): its defaults; a real brake waits for
# the operator: READY (valve at its safe 0 V) until armed. Until the operator
# socket exists (issue 12) arm it by a scripted command, e.g.
#   --set 'supervisor.commands=[{t_s: 5, command: arm}]'
# Wire the e-stop's auxiliary contact and the watchdog relay (docs/supervisor.md,
# "The safety chain") to CAN signals in hal.socketcan and name them here:
#   estop: {channel: estop}, watchdog: {channel: watchdog}
supervisor:
  arm: operator

log:
  decimation: 10

summary:
  warmup_s: 2
