# Blender's own glTF importer on the animated files of make_files.sh: one shape key per morph
# target, named after the input, and at three times the evaluated vertex positions match the
# frames `animate --frames` wrote, within 1e-5 of the bounding-box diagonal (the baked rigid
# animation: one shape key per sample, rigid_0000, ...; exact at its first and last keys, within
# its bake's 0.1 % between samples).
# Usage: blender --background --factory-startup --python blender_import.py -- DIR
import sys

import numpy

numpy.bool = bool  # Debian's Blender 3.4 importer still uses numpy.bool, gone in numpy 1.24

import bpy

TOLERANCE = 1e-5  # of the bounding-box diagonal
BAKE_TOLERANCE = 1e-3  # animate -o's default bake of a rigid path
FRAMES_FPS = 4    # make_files.sh writes frames at 4 fps
SET = ["letter_g", "cylinder"]
# name: morph target names (or the prefix of a bake's numbered samples), sampled times (s) or
# (time, tolerance) pairs. Between keys for LINEAR and STEP; at the keys for
# CUBICSPLINE, since Blender 3.4 imports it as Bézier keys with automatic handles (it drops the
# file's tangents), which agree with the file only at the keys.
CASES = {
    "linear": (SET, [0.25, 0.75, 1.5]),
    "step": (SET, [0.25, 0.75, 1.5]),
    "cubic": (SET, [0.5, 1.0, 2.0]),
    "average": (SET, [0.25, 0.75, 1.5]),
    "average_cubic": (SET, [0.5, 1.0, 2.0]),
    "sparse": (["stretched", "lifted"], [0.5, 1.0, 2.0]),
    "inbetween": (SET, [0.25, 0.75, 1.5]),
    "inbetween_cubic": (SET, [1.0, 2.0]),
    "rigid": ("rigid_", [0.0, 2.0, (0.25, BAKE_TOLERANCE), (0.75, BAKE_TOLERANCE), (1.5, BAKE_TOLERANCE)]),
}


def read_obj(path):
    with open(path) as f:
        return numpy.array([[float(x) for x in line.split()[1:4]] for line in f if line.startswith("v ")])


def check(directory, name, targets, times):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=f"{directory}/anim_{name}.glb")
    meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    if len(meshes) != 1:
        return [f"{len(meshes)} mesh objects, expected 1"]
    obj = meshes[0]
    keys = obj.data.shape_keys
    names = [k.name for k in keys.key_blocks] if keys else []
    if isinstance(targets, str):  # a bake's samples: PREFIX0000, PREFIX0001, ...
        targets = [f"{targets}{i:04d}" for i in range(max(len(names) - 1, 0))]
    if names != ["Basis"] + targets:
        return [f"shape keys {names}, expected {['Basis'] + targets}"]
    action = keys.animation_data.action if keys.animation_data else None
    if action is None or len(action.fcurves) != len(targets):
        return [f"expected an action with {len(targets)} F-curves on the shape keys, got {action and len(action.fcurves)}"]
    # The importer widens a key's slider range by the first key's value only (coords[1:2]), so
    # later weights outside [0, 1] would be clamped: widen it to every keyed value, as it means to.
    for fc in action.fcurves:
        block = keys.key_blocks[fc.data_path.split('"')[1]]
        values = [p.co[1] for p in fc.keyframe_points]
        block.slider_min, block.slider_max = min(-1.0, min(values)), max(1.0, max(values))

    problems = []
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    for t in times:
        t, tolerance = t if isinstance(t, tuple) else (t, TOLERANCE)
        frame = t * fps
        if abs(frame - round(frame)) > 1e-9:
            return [f"time {t} s is not a whole frame at {fps} fps"]
        bpy.context.scene.frame_set(round(frame))
        evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
        mesh = evaluated.to_mesh()
        co = numpy.empty(3 * len(mesh.vertices))
        mesh.vertices.foreach_get("co", co)
        evaluated.to_mesh_clear()
        co = co.reshape(-1, 3) @ numpy.array(obj.matrix_world)[:3, :3].T + numpy.array(obj.matrix_world)[:3, 3]
        ours = read_obj(f"{directory}/frames_{name}/frame_{round(t * FRAMES_FPS):04d}.obj")
        if len(co) != len(ours):
            problems.append(f"t={t}: Blender has {len(co)} vertices, ours {len(ours)}")
            continue
        gltf = numpy.column_stack([co[:, 0], co[:, 2], -co[:, 1]])  # Blender Z-up back to glTF Y-up
        diagonal = numpy.linalg.norm(ours.max(axis=0) - ours.min(axis=0))
        error = numpy.abs(gltf - ours).max() / diagonal
        print(f"  {name} t={t}: max |Blender - ours| = {error:.2e} of the diagonal")
        if not error <= tolerance:
            problems.append(f"t={t}: positions differ by {error:.3g} of the diagonal (tolerance {tolerance})")
    return problems


def main():
    directory = sys.argv[sys.argv.index("--") + 1]
    failed = 0
    for name, (targets, times) in CASES.items():
        problems = check(directory, name, targets, times)
        print(f"{'FAIL' if problems else 'ok  '} anim_{name}.glb" + "".join(f"\n       {p}" for p in problems))
        failed += bool(problems)
    print(f"{len(CASES) - failed} passed, {failed} failed")
    sys.stdout.flush()
    # Blender's --python does not turn an exception or sys.exit into its exit status reliably.
    import os
    os._exit(1 if failed else 0)


try:
    main()
except BaseException:
    import os
    import traceback
    traceback.print_exc()
    sys.stdout.flush()
    os._exit(1)
