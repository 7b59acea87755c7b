#!/usr/bin/env python3
# Prototype study for issue 10 item 5 (fast recovery after a plant change), not
# product code: a score test on the identifier's residuals, open loop, on the
# heater-like first-order ARX of tests (tau 30 s, 6 K/V, 20 degC ambient, u held
# at random levels in [0, 5] V, white sensor noise), RLS with the seed's
# directional forgetting (2.81-2.82), lambda 0.999.
#
# Test: g = EWMA_ns(phi * eps) against its covariance EWMA_nl(phi phi^T eps^2):
# T = g^T R^-1 g (2 - a) / a ~ chi^2_3 while the model is right; a persistent
# model error gives g a mean, whatever the sign of u. At T > thr: P += INFL P0.
# The one-step-error ratio test of the unfinished WIP (EWMA of eps^2/(1+phi^T P
# phi), short over long) had too little power at 0.25 s: a x0.5 gain step
# raises that ratio ~2.4x, below its threshold of 9, and it never alarmed.
#
# Measured (issue 10 session note): every step x0.5 ... x2 alarmed once, ~11 s
# after the change, no false alarm in 7-14 simulated hours at 4x the noise;
# recovery of the static gain to 10 %: 42-68 s at Ts 2.5 s, 22-281 s at 0.25 s
# (never without the test). At 0.25 s the inflation size did not matter (1e-3 ..
# 1 P0): what is left is how fast the data carry the gain, not the detector.
#   /usr/bin/python3 scripts/research/score_test_change_detection.py   (~25 s)
import numpy as np
def sim(ts=0.25, steps=30000, hold=80, sigma=0.05, change_at=15000, g=0.5, seed=1):
    a=np.exp(-ts/30); b=6*(1-a); c=20*(1-a)
    rng=np.random.default_rng(seed)
    u=np.zeros(steps); y=np.zeros(steps); x=20.0; up=0; lvl=2.5
    for t in range(steps):
        gg = g if (change_at and t>=change_at) else 1.0
        x = a*x + gg*b*up + c
        y[t]=x+sigma*rng.standard_normal()
        if t%hold==0: lvl=rng.uniform(0,5)
        u[t]=lvl; up=u[t]
    return a,b,c,u,y
INFL=1e-3
ALARM_T=[]
def run(detect, g, ts=0.25, sigma=0.05, change_at=15000, steps=30000, ns=20, nl=2000, thr=40.0, seed=1, lam=0.999):
    a,b,c,u,y=sim(ts,steps,80 if ts<1 else 8,sigma,change_at,g,seed)
    th=np.array([0.9,0.1,0.0]); P0=1e6*np.eye(3); P=P0.copy()
    gs=np.zeros(3); R=np.zeros((3,3)); wr=0.0; hold=0; alarms=0
    last_out=0; k_new=6*g
    als=1.0/ns; all_=1.0/nl
    for t in range(1,steps):
        phi=np.array([y[t-1],u[t-1],1.0])
        eps=y[t]-phi@th
        pphi=P@phi; s=phi@pphi
        K=pphi/(1+s)
        # directional forgetting (seed 2.81-2.82)
        Pn=P-np.outer(K,pphi)
        if s>1e-300:
            r=lam-(1-lam)/s
            Pn=P-(r/(1+r*s))*np.outer(pphi,pphi)
        th=th+K*eps; P=0.5*(Pn+Pn.T)
        if detect:
            z=phi*eps
            gs=(1-als)*gs+als*z
            R=(1-all_)*R+all_*np.outer(z,z); wr=(1-all_)*wr+all_
            hold+=1
            if hold>nl//2:
                Rm=R/wr; Rm=Rm+1e-9*np.trace(Rm)*np.eye(3)
                T=gs@np.linalg.solve(Rm,gs)*(2-als)/als
                if T>thr:
                    alarms+=1; ALARM_T.append(t); hold=0; P=P+P0*INFL; gs[:]=0
        k=th[1]/(1-th[0])
        if change_at and t>=change_at and abs(k/k_new-1)>0.1: last_out=t
    rec = (last_out+1-change_at)*ts if change_at else 0
    return rec, alarms, th
for ts in (2.5,0.25):
    for g in (0.5,0.6,1.5,2.0):
        steps=3000 if ts>1 else 30000
        on=run(True,g,ts=ts,steps=steps,change_at=steps//2)
        off=run(False,g,ts=ts,steps=steps,change_at=steps//2)
        left = (steps - steps // 2) * ts  # a recovery this long is none: the run ended outside the band
        fmt = lambda r: "never" if r >= left else f"{r:.1f} s"
        print(f"Ts {ts} s, gain x{g}: with the test back within 10 % after {fmt(on[0])} ({on[1]} alarms), without {fmt(off[0])}")
for ts in (2.5,0.25):
    for seed in (1,2,3):
        steps=20000 if ts>1 else 100000
        on=run(True,1.0,ts=ts,sigma=0.2,change_at=0,steps=steps,seed=seed)
        print(f"steady ts {ts} seed {seed}: false alarms {on[1]} in {steps*ts/3600:.1f} h")
