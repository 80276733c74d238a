#!/usr/bin/env python3
"""Per-call overhead of the Python binding (issue #21): reuleaux.analyze_points on 20 000 points
of a sampled torus, with given normals and with estimated ones, against the same analysis timed
inside C++ in the same run (reuleaux._reuleaux._seconds_in_cpp: no numpy conversion, no JSON
parsing in Python).

    PYTHONPATH=build/python python3 analysis/bench/bench_python.py
"""
import time

import numpy as np

import reuleaux
from reuleaux import _reuleaux

rng = np.random.default_rng(21)
n = 20000
u, v = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 2 * np.pi, n)
R, r = 3.0, 1.0
points = np.c_[(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)]
normals = np.c_[np.cos(v) * np.cos(u), np.cos(v) * np.sin(u), np.sin(v)]


def best(f, reps=10):
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


print("| call, 20 000 points | Python (ms) | C++ alone (ms) | overhead (ms) | ratio |")
print("|---|---|---|---|---|")
py = best(lambda: reuleaux.analyze_points(points, normals))
cpp = min(_reuleaux._seconds_in_cpp(points, normals, 1) for _ in range(10))
print("| analyze_points, given normals | %.2f | %.2f | %.2f | %.3f |" % (py * 1e3, cpp * 1e3, (py - cpp) * 1e3, py / cpp))
py = best(lambda: reuleaux.analyze_points(points))
print("| analyze_points, estimated normals | %.2f | – | – | – |" % (py * 1e3))
T = reuleaux.se3_exp(np.r_[0.3, -0.2, 1.0, 0.1, 0.2, 0.3])
k = 20000
t0 = time.perf_counter()
for _ in range(k):
    reuleaux.se3_log(T)
print("\nse3_log through Python: %.2f µs a call (the C++ call alone is about 0.05 µs: the rest is the binding)" % ((time.perf_counter() - t0) / k * 1e6))
