#!/usr/bin/env python3
"""Two builds of examples/scaling.rs, run in turn on the 4000-particle lattice cluster: the median
of the pair-by-pair ratio of their printed s/step (paper/performance.md §7).
Usage: python3 scripts/ab_steps.py BIN_A BIN_B LAW STEPS ROUNDS [THREADS]   (LAW: hertz|dry|wet)"""
import os, subprocess, sys, statistics
a, b, law, steps, rounds = sys.argv[1:6]
threads = sys.argv[6] if len(sys.argv) > 6 else "1"
env = dict(os.environ, CAPDEM_LAW=law, CAPDEM_STEPS=steps, RAYON_NUM_THREADS=threads)
def one(binary):
    out = subprocess.run([binary, "4000"], env=env, capture_output=True, text=True, check=True).stdout
    row = out.strip().splitlines()[-1].split("|")
    return float(row[4])
ta, tb, r = [], [], []
for _ in range(int(rounds)):
    x, y = one(a), one(b)
    ta.append(x); tb.append(y); r.append(x / y)
m = statistics.median
print(f"{law} A {m(ta)*1e3:.4f} ms/step ({min(ta)*1e3:.4f}-{max(ta)*1e3:.4f})  B {m(tb)*1e3:.4f} ({min(tb)*1e3:.4f}-{max(tb)*1e3:.4f})  A/B median {m(r):.3f} ({min(r):.3f}-{max(r):.3f})  ns/particle-step A {m(ta)/4000*1e9:.0f} B {m(tb)/4000*1e9:.0f}")
