#!/usr/bin/env python3
"""Blender from Python against the same calls from C++, in one run (issue 20's goal: within 10 %).

1M vertices x 8 dense targets (random, as bench_blend.cpp's BM_Blend8Targets), every coefficient
changing each frame. Both loops drive the same Blender object on the same weights: the Python loop
calls Blender.set_weights per frame; the yardstick (_multimorph._time_set_weights) makes the same
calls in a C++ loop. Rounds alternate between the two.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/bench_python_blender.py [--vertices N] [--rounds R]
"""

import argparse
import statistics
import time

import numpy as np

import multimorph as mm
from multimorph import _multimorph


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=1_000_000)
    parser.add_argument("--targets", type=int, default=8)
    parser.add_argument("--frames", type=int, default=20, help="set_weights calls per round")
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()

    n = args.targets + 1
    rng = np.random.default_rng(1)
    positions = rng.uniform(-1.0, 1.0, size=(n, args.vertices, 3))
    faces = np.zeros((0, 3), np.int32)  # the blend needs no connectivity
    s = mm.CompatibleSet([f"object{i}" for i in range(n)], faces, positions)
    del positions
    b = mm.Blender(s, sparse_fraction=0.0)
    frames = np.arange(args.frames)[:, None]
    weights = 0.1 * np.arange(n)[None, :] + 0.01 * (frames % 7)  # every coefficient changes each frame
    weights[:, 0] = 0.0

    b.set_weights(weights[0])  # warm up: pages touched, threads started
    _multimorph._time_set_weights(b, weights)
    cpp, py = [], []
    for _ in range(args.rounds):
        cpp.append(_multimorph._time_set_weights(b, weights) / args.frames)
        start = time.perf_counter()
        for w in weights:
            b.set_weights(w)
        py.append((time.perf_counter() - start) / args.frames)
    # Paired rounds share the machine's load at the time: the median of their ratios, and the best
    # round of each (the least disturbed), are the robust figures on a shared machine.
    ratios = [p / c for p, c in zip(py, cpp)]
    print(f"Blender.set_weights, {args.vertices} vertices x {args.targets} targets, {args.rounds} rounds of "
          f"{args.frames} frames, ms per frame (median / best round)")
    print(f"  C++ loop    {1e3 * statistics.median(cpp):8.3f} / {1e3 * min(cpp):8.3f}")
    print(f"  Python loop {1e3 * statistics.median(py):8.3f} / {1e3 * min(py):8.3f}")
    print(f"  ratio Python / C++: {statistics.median(ratios):.3f} (median of rounds), {min(py) / min(cpp):.3f} (best rounds)")

if __name__ == "__main__":
    main()
