"""Writes the rotation tests' shapes (tests/rigid_shapes.h, the same formulas) as compatible sets,
for the README's pictures and measurements: a capped tube of length 4 and radius 0.4 (41 rings x 16
segments) with
  turn.glb    the tube turned by 90 deg about z, and by 45 deg (an in-between: the half-way answer),
              30 and 60 deg;
  bend.glb    the tube bent by 180 deg in the xy plane, and by 90, 60 and 120 deg;
  knight.glb  the tube's last third turned by 90 deg at the neck (REFERENCE section 8), and by
              45, 30 and 60 deg.
Each set's objects: straight, full, half, third, two_thirds. NAME.box holds the box around them all,
5 % larger (render --frame-box), NAME_half.obj the half-way answer.
Usage: PYTHONPATH=build/release/python python3 docs/rotation_sets.py OUT_DIR
"""

import math
import pathlib
import sys

import numpy as np

import multimorph as mm

LENGTH, RADIUS, RINGS, SEGMENTS = 4.0, 0.4, 41, 16


def tube():
    a = 2 * math.pi * np.arange(SEGMENTS) / SEGMENTS
    rings = [np.column_stack([np.full(SEGMENTS, -LENGTH / 2 + LENGTH * r / (RINGS - 1)), RADIUS * np.cos(a),
                              RADIUS * np.sin(a)]) for r in range(RINGS)]
    V = np.vstack(rings + [[[-LENGTH / 2, 0, 0], [LENGTH / 2, 0, 0]]])
    first = RINGS * SEGMENTS
    at = lambda r, s: r * SEGMENTS + s % SEGMENTS  # noqa: E731
    F = []
    for r in range(RINGS - 1):
        for s in range(SEGMENTS):
            F += [[at(r, s), at(r + 1, s), at(r + 1, s + 1)], [at(r, s), at(r + 1, s + 1), at(r, s + 1)]]
    for s in range(SEGMENTS):
        F += [[first, at(0, s), at(0, s + 1)], [first + 1, at(RINGS - 1, s + 1), at(RINGS - 1, s)]]
    F = np.array(F, dtype=np.int32)
    volume = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum()
    return V, (F if volume > 0 else F[:, ::-1].copy())  # faces outward


def rotation_z(radians):
    c, s = math.cos(radians), math.sin(radians)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def turned(V, degrees):
    return V @ rotation_z(math.radians(degrees)).T


def bent(V, degrees):
    beta = math.radians(degrees)
    rho = LENGTH / beta
    phi = (V[:, 0] + LENGTH / 2) / rho
    return np.column_stack([-LENGTH / 2 + (rho - V[:, 1]) * np.sin(phi), rho - (rho - V[:, 1]) * np.cos(phi), V[:, 2]])


def knight(V, degrees):
    neck, width = LENGTH / 6, LENGTH / 3
    s = np.clip((V[:, 0] - (neck - width / 2)) / width, 0, 1)
    turn = math.radians(degrees) * s * s * (3 - 2 * s)  # smoothstep over the neck
    c, n = np.cos(turn), np.sin(turn)
    x, y = V[:, 0] - neck, V[:, 1]
    return np.column_stack([c * x - n * y + neck, n * x + c * y, V[:, 2]])


def main():
    out = pathlib.Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    V, F = tube()
    names = ["straight", "full", "half", "third", "two_thirds"]
    for name, shape, angle in (("turn", turned, 90), ("bend", bent, 180), ("knight", knight, 90)):
        shapes = [V] + [shape(V, angle * f) for f in (1, 1 / 2, 1 / 3, 2 / 3)]
        mm.write_set(out / f"{name}.glb", mm.CompatibleSet(names, F, np.stack(shapes)))
        mm.write_mesh(out / f"{name}_half.obj", shapes[2], F)
        lo, hi = np.min([s.min(axis=0) for s in shapes], axis=0), np.max([s.max(axis=0) for s in shapes], axis=0)
        pad = 0.05 * (hi - lo)
        (out / f"{name}.box").write_text(",".join(f"{x:.6g}" for x in (*(lo - pad), *(hi + pad))) + "\n")
    print(f"wrote turn.glb, bend.glb, knight.glb, their half-way shapes and frame boxes to {out}")


main()
