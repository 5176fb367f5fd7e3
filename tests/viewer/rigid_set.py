"""Writes a large set for tests/viewer/rigid_time.mjs: a capped tube of RINGS x SEGMENTS vertices
(391 x 256 + 2 = 100,098 by default) along x, and 8 copies twisted about its axis and turned about z
along its length by different amounts (bench/bench_rigid.cpp's deformations), so every triangle's
rotation differs.
Usage: PYTHONPATH=build/release/python python3 tests/viewer/rigid_set.py OUT.glb [RINGS SEGMENTS]
"""

import math
import sys

import numpy as np

import multimorph as mm

TARGETS = 8


def tube(rings, segments, length=6.0, radius=1.0):
    a = 2 * math.pi * np.arange(segments) / segments
    x = np.repeat(-length / 2 + length * np.arange(rings) / (rings - 1), segments)
    V = np.column_stack([x, radius * np.tile(np.cos(a), rings), radius * np.tile(np.sin(a), rings)])
    V = np.vstack([V, [[-length / 2, 0, 0], [length / 2, 0, 0]]])
    r, s = np.meshgrid(np.arange(rings - 1), np.arange(segments), indexing="ij")
    at = lambda r, s: r * segments + s % segments  # noqa: E731
    quads = np.stack([at(r, s), at(r + 1, s), at(r + 1, s + 1), at(r, s + 1)], axis=-1).reshape(-1, 4)
    F = np.vstack([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    first, s = rings * segments, np.arange(segments)
    F = np.vstack([F, np.column_stack([np.full(segments, first), at(0, s), at(0, s + 1)]),
                   np.column_stack([np.full(segments, first + 1), at(rings - 1, s + 1), at(rings - 1, s)])])
    volume = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum()
    return V, (F if volume > 0 else F[:, ::-1]).astype(np.int32).copy()


def deformed(V, a, length=6.0):
    along = V[:, 0] / (length / 2)  # -1..1
    t, b = a * along, 0.5 * a * along
    y, z = V[:, 1] * np.cos(t) - V[:, 2] * np.sin(t), V[:, 1] * np.sin(t) + V[:, 2] * np.cos(t)  # twist about x
    x, y = V[:, 0] * np.cos(b) - y * np.sin(b), V[:, 0] * np.sin(b) + y * np.cos(b)  # turn about z
    return np.column_stack([x, y, z])


if __name__ == "__main__":
    out = sys.argv[1]
    rings, segments = (int(sys.argv[2]), int(sys.argv[3])) if len(sys.argv) > 3 else (391, 256)
    V, F = tube(rings, segments)
    shapes = np.stack([deformed(V, 0.25 * i) for i in range(TARGETS + 1)])
    mm.write_set(out, mm.CompatibleSet([f"object{i}" for i in range(TARGETS + 1)], F, shapes))
    print(f"{out}: {len(V)} vertices, {len(F)} faces, {TARGETS + 1} objects")
