#!/usr/bin/env python3
"""End-to-end tests of cmracd as a bench service (issue 12, docs/service.md).

The real daemon on the simulated air heater, on the real clock, with
NOTIFY_SOCKET and WATCHDOG_USEC pointed at a receiver of this script, and
driven with cmracctl. One scenario per invocation (one ctest test each):

  service_e2e.py CMRACD CMRACCTL PROFILE SCENARIO

Scenarios: notify_watchdog, operator_session, fault_acknowledge,
persistence, reload, stop_ramp. Each prints what it checked and exits 1 on the first
broken expectation (with the daemon's log).
"""
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

CMRACD, CMRACCTL, PROFILE, SCENARIO = sys.argv[1:5]
PERIOD = 0.05  # s: a fast heater loop, so that a tick boundary is never far
SAFE_U = 0.0   # the heater's safe value (V)
# The heater, armed by the operator, a PI as the profile's fallback (the
# controller one may switch to), a measurement loss that latches.
BASE_SETS = [
    f"loop.period_s={PERIOD}",
    "supervisor.arm=operator",
    "supervisor.measurement_lost.latched=true",
    "supervisor.fallback={type: pi, kp: 0.5, ki_per_s: 0.0167, reference_model: {order: 1, time_constant_s: 30}}",
]


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)
    print(f"ok: {what}", flush=True)


class NotifyReceiver:
    """systemd's side of sd_notify: a datagram socket, every message timed."""

    def __init__(self, path):
        self.path = path
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.sock.bind(path)
        self.sock.settimeout(0.1)
        self.messages = []  # (monotonic time, text)
        self.lock = threading.Lock()
        self.done = False
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.done:
            try:
                data = self.sock.recv(4096)
            except socket.timeout:
                continue
            except OSError:
                return
            with self.lock:
                self.messages.append((time.monotonic(), data.decode(errors="replace")))

    def times_of(self, field):
        with self.lock:
            return [t for t, m in self.messages if field in m.split("\n")]

    def texts(self):
        with self.lock:
            return [m for _, m in self.messages]

    def wait_for(self, field, after=0.0, timeout=10.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if any(t > after for t in self.times_of(field)):
                return True
            time.sleep(0.02)
        return False

    def close(self):
        self.done = True
        self.sock.close()


class Daemon:
    def __init__(self, work, sets=(), state_dir=None, profile=PROFILE, watchdog_usec=1_000_000, name="d"):
        self.work = work
        self.sock = os.path.join(work, f"{name}.sock")
        self.log = os.path.join(work, f"{name}.csv")
        self.err_path = os.path.join(work, f"{name}.err")
        self.notify = NotifyReceiver(os.path.join(work, f"{name}.notify"))
        env = dict(os.environ, NOTIFY_SOCKET=self.notify.path, WATCHDOG_USEC=str(watchdog_usec))
        env.pop("JOURNAL_STREAM", None)
        args = [CMRACD, "--config", profile, "--clock", "real", "--socket", self.sock, "--log", self.log]
        if state_dir:
            args += ["--state-dir", state_dir]
        for s in BASE_SETS + list(sets):
            args += ["--set", s]
        self.started = time.monotonic()
        self.err = open(self.err_path, "w")
        self.proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=self.err, env=env)
        if not self.notify.wait_for("READY=1", timeout=15):
            raise Failure("READY=1 never arrived:\n" + self.stderr())
        print("ok: READY=1 received", flush=True)
        # READY=1 comes once the HAL is active; the supervisor leaves INIT at the first tick.
        self.wait_status(lambda s: int(s["tick"]) >= 1, "the first tick")

    def stderr(self):
        self.err.flush()
        with open(self.err_path) as f:
            return f.read()

    def wait_log(self, text, timeout=10.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if text in self.stderr():
                return True
            time.sleep(0.05)
        return False

    def ctl(self, *args, expect=0):
        r = subprocess.run([CMRACCTL, "--socket", self.sock, *args], capture_output=True, text=True, timeout=20)
        if expect is not None and r.returncode != expect:
            raise Failure(f"cmracctl {' '.join(args)}: exit {r.returncode} (want {expect})\n"
                          f"stdout: {r.stdout}\nstderr: {r.stderr}")
        return r

    def status(self):
        return json.loads(self.ctl("--json", "status").stdout)["status"]

    def wait_status(self, pred, what, timeout=10.0):
        end = time.monotonic() + timeout
        st = None
        while time.monotonic() < end:
            st = self.status()
            if pred(st):
                return st
            time.sleep(0.05)
        raise Failure(f"{what}: not reached in {timeout} s; last status {json.dumps(st)[:600]}")

    def send(self, sig):
        self.proc.send_signal(sig)

    def stop(self, sig=signal.SIGTERM, timeout=10):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            rc = self.proc.wait()
        self.notify.close()
        self.err.close()
        return rc

    def log_rows(self):
        with open(self.log) as f:
            header = f.readline().strip().split(",")
            rows = [dict(zip(header, line.strip().split(","))) for line in f if line.strip()]
        return rows


class Session:
    """A client of its own that holds control on one connection (varlink framing)."""

    def __init__(self, path):
        self.s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.s.connect(path)
        self.s.settimeout(10)
        self.buf = b""

    def call(self, method, parameters=None):
        msg = {"method": method}
        if parameters is not None:
            msg["parameters"] = parameters
        self.s.sendall(json.dumps(msg).encode() + b"\0")
        while b"\0" not in self.buf:
            chunk = self.s.recv(65536)
            if not chunk:
                raise Failure(f"{method}: the daemon closed the connection")
            self.buf += chunk
        reply, self.buf = self.buf.split(b"\0", 1)
        return json.loads(reply)

    def close(self):
        self.s.close()


def status_field(st, *path):
    for p in path:
        st = st[p]
    return st


def state_of(st):
    return str(status_field(st, "state")).upper()


# ---------------------------------------------------------------- scenarios

def notify_watchdog(work):
    # A 3 s stall of the loop at t = 4 s (the sim's `stall` fault sleeps in the read).
    d = Daemon(work, sets=["hal.sim.faults=[{kind: stall, start_s: 4, value: 3}]"])
    try:
        time.sleep(9.0)
        check(any(m.startswith("STATUS=") for m in d.notify.texts()), "STATUS= lines sent")
        pings = d.notify.times_of("WATCHDOG=1")
        check(len(pings) >= 6, f"watchdog pings while the loop runs ({len(pings)} in 9 s at WATCHDOG_USEC 1 s)")
        gaps = [b - a for a, b in zip(pings, pings[1:])]
        check(max(gaps) >= 1.5, f"the pings stopped during the 3 s stall (longest gap {max(gaps):.2f} s)")
        normal = sorted(gaps)[len(gaps) // 2]
        check(normal <= 0.6, f"pings every half interval otherwise (median gap {normal:.2f} s)")
        stall_end = pings[gaps.index(max(gaps)) + 1]
        check(any(t > stall_end for t in pings[gaps.index(max(gaps)) + 1:]) or pings[-1] >= stall_end,
              "pings resumed after the stall")
        check(d.wait_log("has not ticked"), "the stall is in the log")
    finally:
        rc = d.stop()
    check(rc in (0, 3), f"SIGTERM ends it (exit {rc}; 3: the stall's overrun was a fault)")
    check(d.notify.times_of("STOPPING=1") != [], "STOPPING=1 sent at the stop")


def operator_session(work):
    d = Daemon(work)
    try:
        st = d.status()
        check(state_of(st) == "READY", f"disarmed at the start (state {st['state']})")
        a = Session(d.sock)
        r = a.call("io.cmracd.Control.TakeControl", {"name": "bench-automation"})
        check("error" not in r, f"the first client takes control ({r})")
        b = d.ctl("arm", expect=1)
        check("bench-automation" in b.stderr + b.stdout and "usy" in b.stderr + b.stdout,
              f"a second client is told busy, naming the owner ({b.stderr.strip()})")
        r = a.call("io.cmracd.Control.Arm")
        check("error" not in r, f"the owner arms ({r})")
        d.wait_status(lambda s: state_of(s) == "RUNNING", "RUNNING after Arm")
        a.close()  # control released on disconnect
        time.sleep(0.3)

        # Set-point change with a ramp: 1 degC/s from the program's set-point to 6 degC away.
        sp0 = float(d.status()["setpoint"])
        target = sp0 + 6.0 if sp0 < 40.0 else sp0 - 6.0
        d.ctl("set-setpoint", f"{target}", "--ramp", "1")
        t0 = time.monotonic()
        time.sleep(2.0)
        st = d.status()
        moved = abs(float(st["setpoint"]) - sp0)
        elapsed = time.monotonic() - t0
        check(0.5 * elapsed <= moved <= elapsed + 0.2 and moved < 6.0,
              f"the set-point ramps at 1 degC/s ({moved:.2f} degC in {elapsed:.1f} s)")
        d.wait_status(lambda s: abs(float(s["setpoint"]) - target) < 1e-9, "the ramp reaches its target", timeout=12)
        print("ok: the ramp ends at the target", flush=True)

        # Bumpless switch to the fallback PI and back. Bound: the applied value
        # moves by no more than the output's rate limit allows (1 V/s x period)
        # plus 1e-9 in any tick after the switch: the blend and the rate limit
        # hold the bump to what the bench already accepts.
        t_switch = float(d.status()["t_s"])
        d.ctl("switch-controller", "fallback")
        d.wait_status(lambda s: s["controller"] == "fallback", "the fallback selected")
        time.sleep(1.5)
        d.ctl("switch-controller", "primary")
        d.wait_status(lambda s: s["controller"] == "primary", "the primary selected again")
        time.sleep(1.0)
        t_switch_end = float(d.status()["t_s"])  # before Disarm, whose step to the safe value is no bump

        # Freeze: the parameters hold still while the loop runs.
        d.ctl("freeze")
        s1 = d.wait_status(lambda s: s["frozen"] is True, "frozen")
        time.sleep(2.0)
        s2 = d.status()
        check(s1["parameters"] == s2["parameters"] and s1["estimates"] == s2["estimates"],
              "frozen: parameters and estimates unchanged over 2 s")
        d.ctl("unfreeze")
        d.wait_status(lambda s: s["frozen"] is False, "unfrozen")
        d.ctl("disarm")
        d.wait_status(lambda s: state_of(s) == "READY", "READY after Disarm")
        r = d.ctl("hold", expect=1)
        check("READY" in (r.stderr + r.stdout).upper(), f"hold refused when disarmed, with the state ({r.stderr.strip()})")
    finally:
        rc = d.stop()
    check(rc == 0, f"SIGTERM exits 0 (exit {rc})")
    rows = d.log_rows()
    bound = 1.0 * PERIOD + 1e-9
    worst = 0.0
    for prev, row in zip(rows, rows[1:]):
        if t_switch < float(row["t"]) <= t_switch_end and row["u"] not in ("", "nan") and prev["u"] not in ("", "nan"):
            worst = max(worst, abs(float(row["u"]) - float(prev["u"])))
    check(worst <= bound, f"no bump at the switches: largest step of u {worst:.4f} V <= {bound:.4f} V")


def fault_acknowledge(work):
    # NaN readings for 1 s at t = 3 s: measurement_lost, latched here.
    d = Daemon(work, sets=["hal.sim.faults=[{kind: nan, start_s: 3, duration_s: 1}]"])
    try:
        d.ctl("arm")
        d.wait_status(lambda s: state_of(s) == "RUNNING", "RUNNING")
        st = d.wait_status(lambda s: state_of(s) == "FAULT", "FAULT on the injected NaN", timeout=8)
        check("measurement_lost" in json.dumps(st["active_faults"]) + json.dumps(st.get("latched_faults", "")),
              "the fault is named")
        time.sleep(2.0)  # the NaNs are over
        st = d.status()
        check(state_of(st) == "FAULT", "still FAULT after the condition cleared (latched)")
        check(float(st["u"]) == SAFE_U, f"the actuator at the safe value ({st['u']})")
        r = d.ctl("arm", expect=1)
        check("acknowledge" in (r.stderr + r.stdout).lower(), f"arm refused before acknowledge ({r.stderr.strip()})")
        d.ctl("acknowledge-faults")
        d.wait_status(lambda s: state_of(s) == "READY", "READY after AcknowledgeFaults")
        d.ctl("arm")
        d.wait_status(lambda s: state_of(s) == "RUNNING", "RUNNING again")
    finally:
        rc = d.stop()
    check(rc == 3, f"a run that went through a fault exits 3 (exit {rc})")
    rows = d.log_rows()
    # Within one tick of detection: the first row with y = nan has u = safe.
    first_nan = next(i for i, r in enumerate(rows) if r["y"] == "nan")
    check(float(rows[first_nan]["u"]) == SAFE_U, f"safe value in the tick of detection (t = {rows[first_nan]['t']})")


def persistence(work):
    state = os.path.join(work, "state")
    os.mkdir(state)
    d = Daemon(work, state_dir=state, name="first")
    try:
        d.ctl("arm")
        d.wait_status(lambda s: state_of(s) == "RUNNING", "RUNNING")
        time.sleep(4.0)
        d.ctl("freeze")  # what is saved is then what GetStatus shows
        saved_status = d.wait_status(lambda s: s["frozen"] is True, "frozen")
        time.sleep(0.3)
        saved_status = d.status()
    finally:
        rc = d.stop()
    check(rc == 0, f"SIGTERM exits 0 (exit {rc})")
    path = os.path.join(state, "adaptation.json")
    check(os.path.exists(path), "the adaptation was saved at SIGTERM")
    with open(path) as f:
        saved = json.load(f)
    check(len(saved["values"]) == len(saved["names"]) > 0, f"{len(saved['values'])} named values saved")

    d = Daemon(work, state_dir=state, name="second")
    try:
        check(d.wait_log("warm start from"), "restored at the restart (the log says so)")
        st = d.status()
        check(st["parameters"] == saved_status["parameters"] and st["estimates"] == saved_status["estimates"],
              f"the restored parameters and estimates are the saved ones ({st['parameters']}, {st['estimates']})")
        r = d.ctl("save-parameters")
        check(r.returncode == 0, "SaveParameters applied")
    finally:
        d.stop()

    with open(path, "w") as f:
        f.write('{"format": "cmracd-adaptation", "version": 1, "values": [1, 2')  # truncated
    d = Daemon(work, state_dir=state, name="third")
    try:
        err = d.stderr()
        check("ignored" in err and "adaptation.json" in err, "a corrupt state file is reported and ignored")
        st = d.status()
        check(state_of(st) == "READY", "and the daemon runs on")
        d.ctl("arm")  # one step fills the estimates in the status
        t_arm = int(st["tick"])
        st = d.wait_status(lambda s: state_of(s) == "RUNNING" and int(s["tick"]) > t_arm + 2 and s["estimates"], "armed")
        check(st["estimates"] != saved_status["estimates"],
              f"from the profile's initial estimates ({st['estimates']}), not the saved ones: the restore above was no accident")
    finally:
        rc = d.stop()
    check(rc == 0, f"exit 0 after a corrupt state file (exit {rc})")


def reload(work):
    profile_copy = os.path.join(work, "heater.yaml")
    with open(PROFILE) as f:
        text = f.read()
    with open(profile_copy, "w") as f:
        f.write(text)
    d = Daemon(work, profile=profile_copy)
    try:
        d.ctl("arm")
        d.wait_status(lambda s: state_of(s) == "RUNNING", "RUNNING")
        ready_before = len(d.notify.times_of("READY=1"))
        d.send(signal.SIGHUP)
        check(d.wait_log("reload refused: the supervisor is RUNNING"), "SIGHUP while armed: refused, with the state")
        check(state_of(d.status()) == "RUNNING", "the armed run goes on")
        d.ctl("disarm")
        d.wait_status(lambda s: state_of(s) == "READY", "READY")
        # A broken profile: refused, the old one runs on.
        with open(profile_copy, "w") as f:
            f.write(text.replace("period_s: 400", "period_s: -1"))
        d.send(signal.SIGHUP)
        check(d.wait_log("reload refused, the running profile is kept"), "a bad new profile is refused")
        check(d.proc.poll() is None and state_of(d.status()) == "READY", "the old profile keeps running")
        # A good one, disarmed: accepted; the new run says READY=1 again.
        with open(profile_copy, "w") as f:
            f.write(text.replace("amplitude: 5", "amplitude: 4"))
        t = time.monotonic()
        d.send(signal.SIGHUP)
        check(d.notify.wait_for("READY=1", after=t, timeout=10), "SIGHUP while disarmed: reloaded, READY=1 again")
        check(d.wait_log("reload accepted"), "the reload is in the log")
        time.sleep(0.5)
        st = d.wait_status(lambda s: state_of(s) == "READY", "the new run is disarmed")
        check(len(d.notify.times_of("READY=1")) == ready_before + 1, "one new READY=1")
    finally:
        rc = d.stop()
    check(rc == 0, f"SIGTERM exits 0 after a reload (exit {rc})")


def stop_ramp(work):
    # supervisor.stop: ramp at 2 V/s: SIGTERM walks the heater's voltage down, 0.1 V a tick.
    rate = 2.0
    d = Daemon(work, sets=["supervisor.stop=ramp", f"supervisor.ramp_rate_per_s={rate}"])
    try:
        d.ctl("arm")
        d.wait_status(lambda s: s["u"] is not None and float(s["u"]) > 1.0, "the heater above 1 V", timeout=15)
    finally:
        rc = d.stop()
    check(rc == 0, f"SIGTERM with a ramp exits 0 (exit {rc})")
    rows = d.log_rows()
    last_running = max(i for i, r in enumerate(rows) if r["supervisor_state"] == "2")
    ramp = [float(r["u"]) for r in rows[last_running:]]
    steps = [a - b for a, b in zip(ramp, ramp[1:])]
    check(len(ramp) >= 10, f"the stop ramped over {len(ramp) - 1} ticks (from {ramp[0]:.3f} V)")
    check(all(-1e-9 <= st <= rate * PERIOD + 1e-9 for st in steps),
          f"down by at most {rate * PERIOD:.2f} V a tick (largest {max(steps):.4f} V)")
    check(ramp[-1] == SAFE_U, f"and ends at the safe value ({ramp[-1]})")


SCENARIOS = {f.__name__: f for f in (notify_watchdog, operator_session, fault_acknowledge, persistence, reload,
                                     stop_ramp)}

if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as work:
        try:
            SCENARIOS[SCENARIO](work)
        except Failure as e:
            print(f"FAILED: {e}", flush=True)
            for name in sorted(os.listdir(work)):
                if name.endswith(".err"):
                    print(f"--- {name}:\n" + open(os.path.join(work, name)).read()[-4000:])
            sys.exit(1)
    print(f"{SCENARIO}: passed")
