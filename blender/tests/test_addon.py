"""The Blender add-on in Debian's Blender, one case per run (ctest BlenderAddon<Case>, blender/CMakeLists.txt).

blender --background --factory-startup --python-exit-code 1 --python test_addon.py -- \\
    CASE ADDON_DIR MODULE_DIR ADDON_ZIP MULTIMORPH_CLI SCRATCH_DIR

An operator's ERROR report reaches a script as a RuntimeError carrying the report's text (the user
sees only the report), so "gives an ERROR report, not a traceback" is checked as a RuntimeError
whose text is our message and holds no traceback.
"""

import os
import subprocess
import sys
import traceback

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import addon_utils  # noqa: E402
import bpy  # noqa: E402
import numpy as np  # noqa: E402
from mathutils import Matrix  # noqa: E402

CASE, ADDON_DIR, MODULE_DIR, ADDON_ZIP, CLI, SCRATCH = sys.argv[sys.argv.index("--") + 1:][:6]
ADDON = "multimorph_blender"


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def enable_from_source(module_path=MODULE_DIR):
    sys.path.insert(0, ADDON_DIR)
    addon_utils.enable(ADDON, default_set=True, handle_error=None)
    check(ADDON in bpy.context.preferences.addons, "the add-on is not enabled")
    if module_path is not None:
        bpy.context.preferences.addons[ADDON].preferences.module_path = module_path


def module():
    sys.path.insert(0, MODULE_DIR)
    import multimorph
    return multimorph


def clear_scene():
    # Not read_factory_settings: it would disable the add-on.
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    for mesh in list(bpy.data.meshes):
        bpy.data.meshes.remove(mesh)


def mesh_object(name, V, F, matrix=None):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in V], [], [tuple(f) for f in F])
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.collection.objects.link(obj)
    if matrix is not None:
        obj.matrix_world = matrix
    return obj


def world_vertices(obj):
    """The float32 vertices Blender holds, moved by matrix_world in float64 (exact for the
    matrices used here: entries 0, +-1, 2 and translations by small dyadic numbers)."""
    co = np.empty(3 * len(obj.data.vertices), dtype=np.float32)
    obj.data.vertices.foreach_get("co", co)
    M = np.array(obj.matrix_world, dtype=np.float64)
    return co.reshape(-1, 3).astype(np.float64) @ M[:3, :3].T + M[:3, 3]


def faces(obj):
    obj.data.calc_loop_triangles()
    F = np.empty(3 * len(obj.data.loop_triangles), dtype=np.int32)
    obj.data.loop_triangles.foreach_get("vertices", F)
    return F.reshape(-1, 3)


def select(objects, active):
    for obj in bpy.context.scene.objects:
        obj.select_set(obj in objects)
    bpy.context.view_layer.objects.active = active


def key_positions(obj):
    out = []
    for block in obj.data.shape_keys.key_blocks:
        co = np.empty(3 * len(block.data), dtype=np.float32)
        block.data.foreach_get("co", co)
        out.append(co.reshape(-1, 3))
    return np.array(out)


def evaluated_vertices(obj):
    bpy.context.view_layer.update()
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    evaluated.to_mesh_clear()
    return co.reshape(-1, 3).astype(np.float64)


def expect_error(call, *fragments):
    """Runs an operator call that must end in an ERROR report holding every fragment."""
    before = set(bpy.data.objects.keys())
    try:
        result = call()
    except RuntimeError as e:
        text = str(e)
        check(text.startswith("Error: multimorph: "), f"not our ERROR report: {text}")
        check("Traceback" not in text, f"a traceback reached the user: {text}")
        for fragment in fragments:
            check(fragment in text, f"report {text!r} lacks {fragment!r}")
        check(set(bpy.data.objects.keys()) == before, "a failed operator left objects behind")
        print(f"  ERROR report as expected: {text}")
        return text
    raise Failure(f"expected an ERROR report, the operator returned {result}")


# Exact transforms (see world_vertices): a quarter turn about z, scale 2 in z, a translation.
TURNED = Matrix(((0, -1, 0, 1.5), (1, 0, 0, -2), (0, 0, 2, 0.25), (0, 0, 0, 1)))
MOVED = Matrix(((1, 0, 0, 3), (0, 1, 0, 0), (0, 0, 1, -1), (0, 0, 0, 1)))


def shape_objects(mm, names, resolution=12, matrices=()):
    objects = []
    for i, name in enumerate(names):
        V, F = mm.make_shape(name, resolution)
        objects.append(mesh_object(name, V, F, matrices[i] if i < len(matrices) else None))
    return objects


def case_register():
    enable_from_source(module_path=None)
    for op in ("object.multimorph_make_compatible", "object.multimorph_blend_at_point",
               "import_scene.multimorph_set"):
        group, name = op.split(".")
        try:
            getattr(getattr(bpy.ops, group), name).get_rna_type()
        except KeyError:
            raise Failure(f"{op} not registered") from None
    check(hasattr(bpy.types, "MULTIMORPH_MT_object") and hasattr(bpy.types, "MULTIMORPH_PT_blend"),
          "menu or panel not registered")
    check(hasattr(bpy.types.Object, "multimorph"), "no Object.multimorph settings")
    check(hasattr(bpy.context.preferences.addons[ADDON].preferences, "module_path"), "no module_path preference")
    # Blender ignores PYTHONPATH, so with no folder set the module is not found: a report says how to fix it.
    clear_scene()
    shape = mesh_object("a", *mm_free_cube())
    other = mesh_object("b", *mm_free_cube())
    select([shape, other], shape)
    try:
        import multimorph  # noqa: F401
        print("  multimorph is importable without the preference: the missing-module report is not checked")
    except ImportError:
        expect_error(lambda: bpy.ops.object.multimorph_make_compatible(), "module was not found",
                     "Preferences > Add-ons > multimorph")
        bpy.context.preferences.addons[ADDON].preferences.module_path = "/nonexistent"
        expect_error(lambda: bpy.ops.object.multimorph_make_compatible(), "no multimorph package in /nonexistent")
    addon_utils.disable(ADDON, default_set=True, handle_error=None)
    check(not hasattr(bpy.types.Object, "multimorph"), "unregister left Object.multimorph")


def mm_free_cube():
    V = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    F = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return V, F


COMPAT_OPTIONS = dict(grid="ico:3", measure=False)


def case_make_compatible():
    enable_from_source()
    mm = module()
    clear_scene()
    cube, cylinder, sphere = shape_objects(mm, ["cube", "cylinder", "sphere"], matrices=[None, TURNED, MOVED])
    select([sphere, cube, cylinder], cube)  # the active object is the base; the others follow by name
    check(bpy.ops.object.multimorph_make_compatible(**COMPAT_OPTIONS) == {'FINISHED'}, "not FINISHED")
    obj = bpy.context.active_object
    check(obj.name == "cube_multimorph", f"new object {obj.name}")
    names = [k.name for k in obj.data.shape_keys.key_blocks]
    check(names == ["cube", "cylinder", "sphere"], f"shape keys {names}")

    inputs = [(world_vertices(o), faces(o)) for o in (cube, cylinder, sphere)]
    s = mm.make_compatible(inputs, names=names, **COMPAT_OPTIONS)
    check(len(obj.data.vertices) == s.num_vertices, f"{len(obj.data.vertices)} vertices, module {s.num_vertices}")
    check(np.array_equal(faces(obj), s.faces), "faces differ from the module's")
    keys = key_positions(obj)
    expected = s.positions.astype(np.float32)
    check(np.array_equal(keys, expected),
          f"shape keys differ from the module's positions by {np.abs(keys - expected).max():.3g}")
    check(np.array_equal(evaluated_vertices(obj).astype(np.float32), expected[0]), "the evaluated base differs")
    # The world transforms were applied: the turned cylinder's key is not its local mesh's remesh.
    local = mm.make_compatible([(world_vertices(cube), faces(cube)),
                                (np.array([v.co for v in cylinder.data.vertices], dtype=np.float64),
                                 faces(cylinder))], names=["cube", "cylinder"], **COMPAT_OPTIONS)
    check(np.abs(local.positions[1] - s.positions[1]).max() > 0.1, "world transforms were not applied")
    select([cube, cylinder], cube)
    bpy.ops.object.multimorph_make_compatible(world_space=False, **COMPAT_OPTIONS)
    check(np.array_equal(key_positions(bpy.context.active_object), local.positions.astype(np.float32)),
          "world_space=False: not the local coordinates' result")
    print(f"  {len(names)} shape keys, {s.num_vertices} vertices: equal to make_compatible bit for bit (float32)")

    # The threaded path the UI uses (invoke runs the job on a worker thread): same result, progress seen.
    from multimorph_blender.operators import CompatJob
    job = CompatJob(mm, inputs, names, COMPAT_OPTIONS)
    job.start()
    job.join()
    check(job.error is None, f"threaded job failed: {job.error}")
    check(np.array_equal(job.result.positions, s.positions), "the threaded job's result differs")
    check(job.stage != "starting", "no progress reported")
    # Esc: the progress callback raises, the library stops, the job reports "cancelled".
    job = CompatJob(mm, inputs, names, COMPAT_OPTIONS)
    job.cancelled = True
    job.start()
    job.join()
    check(job.error == "cancelled", f"a cancelled job ended with {job.error!r}")


def case_landmarks():
    enable_from_source()
    mm = module()
    clear_scene()
    cube, capsule = shape_objects(mm, ["cube", "capsule"], resolution=12)
    marks = {}
    for obj in (cube, capsule):
        V = world_vertices(obj)
        # Three far-apart vertices: the highest, the one farthest along +x, the one farthest along -y.
        chosen = [int(np.argmax(V[:, 2])), int(np.argmax(V[:, 0] + 0.01 * V[:, 1])), int(np.argmin(V[:, 1]))]
        for n, vertex in zip((1, 2, 7), chosen):  # numbers need not be consecutive
            obj.vertex_groups.new(name=f"landmark.{n}").add([vertex], 1.0, 'REPLACE')
        obj.vertex_groups.new(name="not a landmark").add([0, 1, 2], 1.0, 'REPLACE')
        marks[obj.name] = chosen
    select([cube, capsule], cube)
    check(bpy.ops.object.multimorph_make_compatible(grid="ico:3") == {'FINISHED'}, "not FINISHED")
    obj = bpy.context.active_object
    import json
    report = json.loads(obj["multimorph_report"])
    outputs = report["landmark_outputs"]
    check(len(outputs) == 3, f"landmark_outputs {outputs}")
    keys = key_positions(obj)
    for i, source in enumerate((cube, capsule)):
        V = world_vertices(source)
        diagonal = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
        for k, (out, vertex) in enumerate(zip(outputs, marks[source.name])):
            # The module puts the output vertex on the landmark within 1e-9 of the diagonal, so the
            # float32 key holds the input's own float32 coordinates exactly.
            error = np.linalg.norm(keys[i][out] - V[vertex]) / diagonal
            check(error <= 1e-9, f"{source.name} landmark {k}: output vertex {out} is {error:.3g} of the "
                                 "diagonal from its landmark")
        check(report["inputs"][i]["landmark_error"] <= 1e-9, f"report's landmark_error {report['inputs'][i]}")
    print(f"  3 landmarks on output vertices {outputs}, each exactly on its landmark in both shape keys")

    # Without the option the groups are ignored (other output vertices, no landmark outputs).
    select([cube, capsule], cube)
    bpy.ops.object.multimorph_make_compatible(grid="ico:3", use_landmarks=False)
    check(json.loads(bpy.context.active_object["multimorph_report"])["landmark_outputs"] == [],
          "use_landmarks=False still used the groups")

    # Mismatched groups: a clear error naming both sets.
    capsule.vertex_groups.remove(capsule.vertex_groups["landmark.7"])
    select([cube, capsule], cube)
    expect_error(lambda: bpy.ops.object.multimorph_make_compatible(grid="ico:3"), "landmark groups differ",
                 "cube has landmark.1, landmark.2, landmark.7", "capsule has landmark.1, landmark.2")
    # A group of two equal vertices is no landmark; nor is an empty group.
    capsule.vertex_groups.new(name="landmark.7").add([3, 4], 1.0, 'REPLACE')
    expect_error(lambda: bpy.ops.object.multimorph_make_compatible(grid="ico:3"),
                 "capsule: vertex group landmark.7 holds 2 vertices")
    capsule.vertex_groups.remove(capsule.vertex_groups["landmark.7"])
    capsule.vertex_groups.new(name="landmark.7")
    expect_error(lambda: bpy.ops.object.multimorph_make_compatible(grid="ico:3"),
                 "capsule: vertex group landmark.7 holds no vertex")


def case_errors():
    enable_from_source()
    mm = module()
    clear_scene()
    cube, sphere, torus = shape_objects(mm, ["cube", "sphere", "torus"])
    select([cube], cube)
    expect_error(lambda: bpy.ops.object.multimorph_make_compatible(), "1 mesh selected",
                 "select two or more closed meshes")
    select([cube, torus], cube)
    expect_error(lambda: bpy.ops.object.multimorph_make_compatible(grid="ico:2"), "genus 1")
    # An open mesh: the sphere with one face deleted.
    mesh = sphere.data
    V = [v.co.copy() for v in mesh.vertices]
    F = [tuple(p.vertices) for p in mesh.polygons][1:]
    open_sphere = mesh_object("open_sphere", V, F)
    select([cube, open_sphere], cube)
    expect_error(lambda: bpy.ops.object.multimorph_make_compatible(grid="ico:2"), "open_sphere", "boundary")
    empty = bpy.data.objects.new("an_empty", None)
    bpy.context.collection.objects.link(empty)
    select([cube, sphere, empty], cube)
    expect_error(lambda: bpy.ops.object.multimorph_make_compatible(), "not meshes: an_empty")
    # A bad option: the library's own message.
    select([cube, sphere], cube)
    expect_error(lambda: bpy.ops.object.multimorph_make_compatible(grid="hex:3"), "hex:3")
    # Blend on an object that is no set.
    select([cube], cube)
    expect_error(lambda: bpy.ops.object.multimorph_blend_at_point(), "not a multimorph set")
    expect_error(lambda: bpy.ops.import_scene.multimorph_set(filepath=os.path.join(SCRATCH, "missing.glb")),
                 "missing.glb")


def case_blend():
    enable_from_source()
    mm = module()
    clear_scene()
    # Made in Blender, as a user would: its cube, cylinder and UV sphere, moved apart.
    bpy.ops.mesh.primitive_cube_add(location=(0, 0, 0))
    bpy.ops.mesh.primitive_cylinder_add(location=(3, 0, 0), vertices=24)
    bpy.ops.mesh.primitive_uv_sphere_add(location=(0, 3, 0), segments=16, ring_count=8)
    bpy.ops.mesh.primitive_cone_add(location=(-3, 0, 0), vertices=12)
    objects = [bpy.data.objects[n] for n in ("Cube", "Cylinder", "Sphere", "Cone")]
    select(objects, objects[0])
    check(bpy.ops.object.multimorph_make_compatible(**COMPAT_OPTIONS) == {'FINISHED'}, "not FINISHED")
    obj = bpy.context.active_object
    names = [k.name for k in obj.data.shape_keys.key_blocks]
    check(names == ["Cube", "Cone", "Cylinder", "Sphere"], f"shape keys {names}")
    s = mm.make_compatible([(world_vertices(bpy.data.objects[n]), faces(bpy.data.objects[n])) for n in names],
                           names=names, **COMPAT_OPTIONS)
    diagonal = max(np.linalg.norm(P.max(axis=0) - P.min(axis=0)) for P in s.positions)
    worst = 0.0
    for point in [(0.0, 1.0), (0.2, 0.1), (-0.3, -0.25), (0.5, -0.4)]:
        for mode in ("RELATIVE", "AVERAGE", "MEAN"):
            check(bpy.ops.object.multimorph_blend_at_point(point=point, mode=mode) == {'FINISHED'}, "not FINISHED")
            ours = evaluated_vertices(obj)
            expected = mm.blend(s, mm.polygon_weights(4, point), mode=mode.lower())
            error = np.abs(ours - expected).max() / diagonal
            worst = max(worst, error)
            check(error <= 1e-5, f"{point} {mode}: Blender's mix is {error:.3g} of the diagonal from mm.blend")
    print(f"  12 blends: Blender's shape key mix within {worst:.2e} of the diagonal of mm.blend")
    # Polygon weights sum to 1, where average and relative agree: the conversion of weights that
    # do not (as a data record's) is checked directly.
    from multimorph_blender.meshes import relative_values
    w = [0.5, 1.0, 0.25, 2.0]
    for mode in ("RELATIVE", "AVERAGE", "MEAN"):
        for block, value in zip(obj.data.shape_keys.key_blocks[1:], relative_values(w, mode)):
            block.value = value
        error = np.abs(evaluated_vertices(obj) - mm.blend(s, w, mode=mode.lower())).max() / diagonal
        check(error <= 1e-5, f"weights {w} {mode}: Blender's mix is {error:.3g} of the diagonal from mm.blend")
    # The sidebar's settings re-blend at once, and mean-value coordinates are honoured.
    obj.multimorph.mode = 'RELATIVE'
    obj.multimorph.coordinates = 'mean-value'
    obj.multimorph.point = (0.1, -0.2)
    expected = mm.blend(s, mm.polygon_weights(4, (0.1, -0.2), coordinates="mean-value"))
    error = np.abs(evaluated_vertices(obj) - expected).max() / diagonal
    check(error <= 1e-5, f"the panel's point: {error:.3g} of the diagonal from mm.blend")
    # The CLI on the same set and point (its OBJ has 6 significant digits: 1e-5 of the diagonal still holds).
    os.makedirs(SCRATCH, exist_ok=True)
    mm.write_set(os.path.join(SCRATCH, "set.glb"), s)
    out = os.path.join(SCRATCH, "blend.obj")
    subprocess.run([CLI, "blend", os.path.join(SCRATCH, "set.glb"), "--polygon", "0.2,0.1", "-o", out], check=True,
                   stdout=subprocess.DEVNULL)
    cli_V, _ = mm.read_mesh(out)
    bpy.ops.object.multimorph_blend_at_point(point=(0.2, 0.1), mode='RELATIVE', coordinates='wachspress')
    error = np.abs(evaluated_vertices(obj) - cli_V).max() / diagonal
    check(error <= 1e-5, f"`multimorph blend --polygon 0.2,0.1`: {error:.3g} of the diagonal from Blender's")
    print(f"  `multimorph blend --polygon 0.2,0.1` within {error:.2e} of the diagonal of Blender's mix")
    expect_error(lambda: bpy.ops.object.multimorph_blend_at_point(point=(2, 2)), "outside the morphing polygon")


def case_import_set():
    enable_from_source()
    mm = module()
    clear_scene()
    names = ["letter_g", "cylinder", "cone"]
    s = mm.make_compatible([mm.make_shape(n, 12) for n in names], names=names, **COMPAT_OPTIONS)
    os.makedirs(SCRATCH, exist_ok=True)
    path = os.path.join(SCRATCH, "set.glb")
    mm.write_set(path, s)
    check(bpy.ops.import_scene.multimorph_set(filepath=path) == {'FINISHED'}, "not FINISHED")
    obj = bpy.context.active_object
    check(obj.name == "set", f"imported as {obj.name}")
    check([k.name for k in obj.data.shape_keys.key_blocks] == names, "shape key names")
    keys = key_positions(obj)
    file = mm.read_set(path).positions  # float32 values in the file
    check(np.array_equal(keys, np.stack([file[..., 0], -file[..., 2], file[..., 1]], axis=-1).astype(np.float32)),
          "the shape keys are not the file's positions turned Y-up to Z-up")
    check(np.array_equal(faces(obj), s.faces), "faces differ")
    # Blender's own glTF importer puts the same file in the same place.
    np.bool = bool  # Debian's Blender 3.4 importer still uses numpy.bool, gone in numpy 1.24
    bpy.ops.import_scene.gltf(filepath=path)
    theirs = [o for o in bpy.context.selected_objects if o.type == 'MESH'][0]
    their_keys = key_positions(theirs)
    M = np.array(theirs.matrix_world)
    if their_keys.shape == keys.shape:
        moved = their_keys.astype(np.float64) @ M[:3, :3].T + M[:3, 3]
        check(np.abs(moved - keys).max() <= 1e-6, "Blender's glTF importer places the set elsewhere")
        print("  the same shape keys as Blender's glTF importer (within 1e-6)")
    else:
        print(f"  Blender's glTF importer made {their_keys.shape} (split vertices): positions not compared")
    check(bpy.ops.import_scene.multimorph_set(filepath=path, y_up=False) == {'FINISHED'}, "not FINISHED")
    check(np.array_equal(key_positions(bpy.context.active_object), file.astype(np.float32)), "y_up=False moved it")
    # The imported set blends like a made one.
    obj = bpy.context.active_object
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.multimorph_blend_at_point(point=(0.1, 0.3), mode='AVERAGE')
    expected = mm.blend(mm.read_set(path), mm.polygon_weights(3, (0.1, 0.3)), mode="average")
    check(np.abs(evaluated_vertices(obj) - expected).max() <= 1e-5 * 3, "the imported set's blend")


def case_install():
    # Blender's own "Install add-on" on the zip the build made, into the scratch user scripts folder.
    user_addons = bpy.utils.user_resource('SCRIPTS', path="addons")
    check(user_addons.startswith(SCRATCH), f"user add-ons in {user_addons}, not the scratch folder {SCRATCH}")
    check(os.path.isfile(ADDON_ZIP), f"no {ADDON_ZIP}")
    check(bpy.ops.preferences.addon_install(filepath=ADDON_ZIP, overwrite=True) == {'FINISHED'}, "install failed")
    check(os.path.isfile(os.path.join(user_addons, ADDON, "__init__.py")), "the zip did not unpack to the add-on")
    check(bpy.ops.preferences.addon_enable(module=ADDON) == {'FINISHED'}, "enable failed")
    import multimorph_blender
    check(os.path.dirname(multimorph_blender.__file__) == os.path.join(user_addons, ADDON),
          f"loaded from {multimorph_blender.__file__}")
    check(multimorph_blender.bl_info["blender"] <= bpy.app.version, "bl_info needs a newer Blender")
    bpy.context.preferences.addons[ADDON].preferences.module_path = MODULE_DIR
    mm = module()
    clear_scene()
    a, b = shape_objects(mm, ["cube", "sphere"], resolution=8)
    select([a, b], a)
    check(bpy.ops.object.multimorph_make_compatible(grid="ico:2", measure=False) == {'FINISHED'}, "not FINISHED")
    check(len(bpy.context.active_object.data.shape_keys.key_blocks) == 2, "two shape keys expected")
    print(f"  installed from {os.path.basename(ADDON_ZIP)} into {user_addons} and used")


CASES = {
    "Register": case_register, "MakeCompatible": case_make_compatible, "Landmarks": case_landmarks,
    "Errors": case_errors, "Blend": case_blend, "ImportSet": case_import_set, "Install": case_install,
}


def main():
    try:
        CASES[CASE]()
        print(f"ok   BlenderAddon{CASE}")
        code = 0
    except Failure as e:
        print(f"FAIL BlenderAddon{CASE}: {e}")
        code = 1
    except BaseException:
        traceback.print_exc()
        code = 1
    sys.stdout.flush()
    # Blender's --python does not turn an exception or sys.exit into its exit status reliably.
    os._exit(code)


main()
