#!/usr/bin/env python3
"""Two builds of examples/scaling.rs on the 4000-particle lattice cluster: the median of the
pair-by-pair ratio of their printed s/step (paper/performance.md §7).
Usage: python3 scripts/ab_steps.py BIN_A BIN_B LAW STEPS ROUNDS [THREADS] [side]   (LAW: hertz|dry|wet)
By default A and B run in turn. With `side` (one thread each) they run at the same time, one
per core, swapping cores every round, so that both see the same host speed (§13: on a host
whose speed drifts, the pair ratios spread 0.80-1.02 in turn and 0.94-1.03 side by side)."""
import os, subprocess, sys, statistics
a, b, law, steps, rounds = sys.argv[1:6]
threads = sys.argv[6] if len(sys.argv) > 6 else "1"
side = len(sys.argv) > 7 and sys.argv[7] == "side"
if side and threads != "1":
    sys.exit("side by side needs one thread each")
env = dict(os.environ, CAPDEM_LAW=law, CAPDEM_STEPS=steps, RAYON_NUM_THREADS=threads)
def start(binary, cpu=None):
    pin = ["taskset", "-c", str(cpu)] if cpu is not None else []
    return subprocess.Popen(pin + [binary, "4000"], env=env, stdout=subprocess.PIPE, text=True)
def seconds(process):
    out, _ = process.communicate()
    if process.returncode != 0:
        sys.exit(f"a run failed with status {process.returncode}")
    return float(out.strip().splitlines()[-1].split("|")[4])
ta, tb, r = [], [], []
for k in range(int(rounds)):
    if side:
        pa, pb = start(a, k % 2), start(b, 1 - k % 2)
        x, y = seconds(pa), seconds(pb)
    else:
        x = seconds(start(a))
        y = seconds(start(b))
    ta.append(x); tb.append(y); r.append(x / y)
m = statistics.median
print(f"{law} A {m(ta)*1e3:.4f} ms/step ({min(ta)*1e3:.4f}-{max(ta)*1e3:.4f})  B {m(tb)*1e3:.4f} ({min(tb)*1e3:.4f}-{max(tb)*1e3:.4f})  A/B median {m(r):.3f} ({min(r):.3f}-{max(r):.3f})  ns/particle-step A {m(ta)/4000*1e9:.0f} B {m(tb)/4000*1e9:.0f}{'  side by side' if side else ''}")
