"""Blender objects to and from the module's arrays: (V, F) of a mesh object, its landmark vertex
groups, and a CompatibleSet as one object with a shape key per member."""

import json
import re

import bpy
import numpy as np

LANDMARK_GROUP = re.compile(r"landmark\.(\d+)")


class InputError(Exception):
    """Input the operator refuses (the message goes to the user as an ERROR report)."""


def mesh_arrays(obj, depsgraph, *, world=True, apply_modifiers=True):
    """(V float64 (n, 3), F int32 (m, 3), {landmark number: vertex}) of a mesh object.

    The evaluated mesh (modifiers applied) when apply_modifiers, else the object's own data; its
    polygons split into triangles; vertices in world coordinates when `world`. Vertex order is
    Blender's, so vertex group members map to rows of V.
    """
    owner = obj.evaluated_get(depsgraph) if apply_modifiers else obj
    mesh = owner.to_mesh()
    try:
        mesh.calc_loop_triangles()
        V = np.empty(3 * len(mesh.vertices), dtype=np.float32)
        mesh.vertices.foreach_get("co", V)
        V = V.reshape(-1, 3).astype(np.float64)
        F = np.empty(3 * len(mesh.loop_triangles), dtype=np.int32)
        mesh.loop_triangles.foreach_get("vertices", F)
        F = F.reshape(-1, 3)
        marks = landmark_vertices(obj, mesh)
    finally:
        owner.to_mesh_clear()
    if world:
        M = np.array(obj.matrix_world, dtype=np.float64)
        V = V @ M[:3, :3].T + M[:3, 3]
    return V, F, marks


def landmark_vertices(obj, mesh):
    """{N: vertex} from the vertex groups named landmark.N: the group's vertex of largest weight.

    \\throw InputError for an empty group or one whose largest weight is shared by several vertices.
    """
    numbers = {}
    for group in obj.vertex_groups:
        m = LANDMARK_GROUP.fullmatch(group.name)
        if m:
            numbers[group.index] = int(m.group(1))
    if not numbers:
        return {}
    best = {index: (0.0, []) for index in numbers}
    for v in mesh.vertices:
        for g in v.groups:
            if g.group in best and g.weight > 0:
                weight, members = best[g.group]
                if g.weight > weight:
                    best[g.group] = (g.weight, [v.index])
                elif g.weight == weight:
                    members.append(v.index)
    marks = {}
    for index, (weight, members) in best.items():
        name = obj.vertex_groups[index].name
        if not members:
            raise InputError(f"{obj.name}: vertex group {name} holds no vertex (assign the landmark's one "
                             "vertex to it)")
        if len(members) > 1:
            raise InputError(f"{obj.name}: vertex group {name} holds {len(members)} vertices of weight "
                             f"{weight:g}: a landmark group needs one vertex")
        marks[numbers[index]] = members[0]
    return marks


def landmark_lists(objects, marks):
    """The module's landmarks argument (one vertex list per input, landmark numbers ascending), or
    None when no input has landmark groups. \\throw InputError unless every input has the same."""
    if not any(marks):
        return None
    numbers = sorted(marks[0])
    for obj, m in zip(objects, marks):
        if sorted(m) != numbers:
            def names(ns):
                return ", ".join(f"landmark.{n}" for n in sorted(ns)) or "none"
            raise InputError(f"landmark groups differ: {objects[0].name} has {names(marks[0])}, {obj.name} has "
                             f"{names(m)} (every input needs the same landmark.N groups)")
    return [[m[n] for n in numbers] for m in marks]


def set_object(context, name, names, faces, positions, *, report=None):
    """A new mesh object for a set (names: N strings, faces (m, 3), positions (N, V, 3)), linked
    to the active collection: the first member as its mesh, every member as a shape key named
    after it (the first is the Basis, the rest relative to it), all values 0. Returns it."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(positions.shape[1])
    mesh.vertices.foreach_set("co", positions[0].astype(np.float32).ravel())
    mesh.loops.add(3 * len(faces))
    mesh.loops.foreach_set("vertex_index", faces.ravel())
    mesh.polygons.add(len(faces))
    mesh.polygons.foreach_set("loop_start", np.arange(0, 3 * len(faces), 3, dtype=np.int32))
    mesh.polygons.foreach_set("loop_total", np.full(len(faces), 3, dtype=np.int32))
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    context.collection.objects.link(obj)
    for i, member in enumerate(names):
        key = obj.shape_key_add(name=member, from_mix=False)
        key.data.foreach_set("co", positions[i].astype(np.float32).ravel())
        # Weights of the morphing spaces leave [0, 1] (extrapolation, relative-mode sums).
        key.slider_min, key.slider_max = -10.0, 10.0
        key.value = 0.0
    obj.data.shape_keys.use_relative = True
    obj.multimorph.is_set = True
    if report is not None:
        obj["multimorph_report"] = json.dumps(report, default=str)
    return obj


def relative_values(weights, mode):
    """Shape key values c_i (i >= 1; key 0 is the Basis) with which Blender's relative mixing
    B + sum c_i (T_i - B) equals the module's blend of `weights` (one per member) in `mode`.

    Exact: every mode is affine in the members (blend.h evaluates them in this same form).
    relative: c_i = w_i (the base's weight ignored); average: w_i / sum w; mean: 1 / N.
    """
    w = np.asarray(weights, dtype=np.float64)
    if mode == 'RELATIVE':
        return w[1:]
    if mode == 'AVERAGE':
        total = w.sum()
        if total == 0:
            raise InputError("average mode: the weights sum to 0")
        return w[1:] / total
    if mode == 'MEAN':
        return np.full(len(w) - 1, 1.0 / len(w))
    raise ValueError(mode)
