"""The add-on's operators: Make compatible, Blend at polygon point, Import multimorph set.

Every failure the user can cause ends as an ERROR report with the library's message, never a
traceback: the module's errors, refused input (meshes.InputError) and a missing module.
"""

import os
import threading

import bpy
import numpy as np
from bpy_extras.io_utils import ImportHelper

from . import blending, meshes, module
from .properties import COORDINATES, MODES


class _Cancelled(Exception):
    """Raised in the progress callback to stop make_compatible (Esc)."""


class CompatJob:
    """One make_compatible call, run on the calling thread (run) or a worker thread (start).

    The library may call progress from any of its threads (never two at once): the callback only
    records the stage, and `on_progress` (which may touch Blender) runs on the main thread alone.
    """

    def __init__(self, mm, inputs, names, options, on_progress=None):
        self.mm, self.inputs, self.names, self.options = mm, inputs, names, options
        self.on_progress = on_progress
        self.stage, self.fraction = "starting", 0.0
        self.cancelled = False
        self.result = None
        self.error = None
        self._main = threading.main_thread()
        self._thread = None

    def _progress(self, stage, fraction):
        if self.cancelled:
            raise _Cancelled()
        self.stage, self.fraction = stage, fraction
        if self.on_progress is not None and threading.current_thread() is self._main:
            self.on_progress(stage, fraction)

    def run(self):
        try:
            self.result = self.mm.make_compatible(self.inputs, names=self.names, progress=self._progress,
                                                  **self.options)
        except _Cancelled:
            self.error = "cancelled"
        except self.mm.Error as e:
            self.error = str(e)
        except Exception as e:  # noqa: BLE001 -- a report, not a traceback, whatever failed
            self.error = f"{type(e).__name__}: {e}"

    def start(self):
        self._thread = threading.Thread(target=self.run, name="multimorph make_compatible", daemon=True)
        self._thread.start()

    def done(self):
        return self._thread is None or not self._thread.is_alive()

    def join(self):
        if self._thread is not None:
            self._thread.join()


METHODS = [
    ('remesh', "Remesh", "Every input resampled on one sphere grid: compact, approximate"),
    ('overlay', "Overlay", "The exact supermesh: every output reproduces its input, at the price of size"),
]
ALIGNS = [
    ('auto', "Auto", "Registration on the sphere: orientation search and non-rigid alignment"),
    ('world', "World", "The maps as they are, in world axes"),
    ('principal', "Principal", "The maps turned to the inputs' principal axes"),
    ('none', "None", "No alignment"),
]
FRAMES = [
    ('own', "Own", "Each output keeps its input's coordinates"),
    ('rigid', "Rigid", "Each output fitted rigidly onto the first"),
    ('similarity', "Similarity", "Each output fitted onto the first with rotation, translation and scale"),
]


class MULTIMORPH_OT_make_compatible(bpy.types.Operator):
    """Make the selected closed meshes compatible: a new object whose base mesh is the active
    object's remesh and whose shape keys are all the inputs (as `multimorph compat`)"""
    bl_idname = "object.multimorph_make_compatible"
    bl_label = "Make compatible"
    bl_options = {'REGISTER', 'UNDO'}

    method: bpy.props.EnumProperty(name="Method", items=METHODS, default='remesh')
    grid: bpy.props.StringProperty(
        name="Grid", default="adaptive:0.003,max=50000",
        description="Sphere grid of the remesh method, as compat -g: ico:L, octa:N, uv:NxM, adaptive:EPS[,max=V]")
    crease_angle: bpy.props.FloatProperty(
        name="Crease angle", default=30.0, min=0.0, max=180.0,
        description="Remesh: edges sharper than this (degrees) are followed")
    simplify: bpy.props.IntProperty(
        name="Simplify to", default=0, min=0, description="Overlay: about this many vertices (0: no simplification)")
    align: bpy.props.EnumProperty(name="Alignment", items=ALIGNS, default='auto')
    frame: bpy.props.EnumProperty(name="Frame", items=FRAMES, default='own',
                                  description="Where the outputs lie (compat --register)")
    use_landmarks: bpy.props.BoolProperty(
        name="Landmarks", default=True,
        description="Vertex groups named landmark.N (N a number, one vertex each, the same N on every input): "
                    "landmark N of every input becomes one output vertex")
    normalize: bpy.props.BoolProperty(name="Normalize", default=False,
                                      description="Centre each output and scale it to diagonal 1")
    world_space: bpy.props.BoolProperty(
        name="World coordinates", default=True,
        description="Use the inputs' world coordinates (their transforms applied); off: each its local ones")
    apply_modifiers: bpy.props.BoolProperty(name="Apply modifiers", default=True,
                                            description="Use the meshes as evaluated, modifiers applied")
    measure: bpy.props.BoolProperty(name="Measure", default=True,
                                    description="Compute the report's distances (Hausdorff, RMS)")

    @classmethod
    def poll(cls, context):
        return context.mode == 'OBJECT'

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "method")
        if self.method == 'remesh':
            layout.prop(self, "grid")
            layout.prop(self, "crease_angle")
        else:
            layout.prop(self, "simplify")
        for name in ("align", "frame", "use_landmarks", "normalize", "world_space", "apply_modifiers", "measure"):
            layout.prop(self, name)

    def _inputs(self, context):
        """(objects, [(V, F)], names, landmarks): the active object first, then the others by name."""
        active = context.active_object
        selected = [o for o in context.selected_objects if o != active]
        if active is None:
            raise meshes.InputError("no active object: select two or more closed meshes")
        objects = [active] + sorted(selected, key=lambda o: o.name)
        others = [o.name for o in objects if o.type != 'MESH']
        if others:
            raise meshes.InputError(f"not meshes: {', '.join(others)} (select only mesh objects)")
        if len(objects) < 2:
            raise meshes.InputError(f"{len(objects)} mesh selected: select two or more closed meshes")
        # Edits by scripts (vertex groups, say) may not be tagged: re-evaluate the inputs.
        for o in objects:
            o.update_tag()
        depsgraph = context.evaluated_depsgraph_get()
        arrays = [meshes.mesh_arrays(o, depsgraph, world=self.world_space, apply_modifiers=self.apply_modifiers)
                  for o in objects]
        landmarks = None
        if self.use_landmarks:
            landmarks = meshes.landmark_lists(objects, [marks for _, _, marks in arrays])
        return objects, [(V, F) for V, F, _ in arrays], [o.name for o in objects], landmarks

    def _options(self, landmarks):
        options = {"method": self.method, "align": self.align, "frame": self.frame, "normalize": self.normalize,
                   "measure": self.measure, "landmarks": landmarks}
        if self.method == 'remesh':
            options.update(grid=self.grid, crease_angle=self.crease_angle)
        elif self.simplify > 0:
            options["simplify"] = self.simplify
        return options

    def _job(self, context, on_progress=None):
        """A CompatJob for the selection, or None after an ERROR report."""
        try:
            mm = module.load()
            objects, inputs, names, landmarks = self._inputs(context)
        except (module.ModuleMissing, meshes.InputError) as e:
            self.report({'ERROR'}, f"multimorph: {e}")
            return None
        self._objects = objects
        return CompatJob(mm, inputs, names, self._options(landmarks), on_progress)

    def _finish(self, context, job):
        if job.error is not None:
            self.report({'ERROR'}, f"multimorph: {job.error}")
            return {'CANCELLED'}
        s = job.result
        active = self._objects[0]
        obj = meshes.set_object(context, f"{active.name}_multimorph", s.names, s.faces, s.positions,
                                report=s.report)
        if not self.world_space:
            obj.matrix_world = active.matrix_world
        for o in context.selected_objects:
            o.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        r = s.report
        text = f"multimorph: {obj.name}: {len(s.names)} shapes, {s.num_vertices} vertices, {len(s.faces)} faces"
        if self.measure and r["inputs"]:
            worst = max(r["inputs"], key=lambda i: i["hausdorff"])
            text += f"; largest Hausdorff {100 * worst['hausdorff']:.3g} % of the diagonal ({worst['name']})"
        self.report({'INFO'}, text)
        for warning in list(r.get("landmark_warnings", [])) + list(r.get("frame_warnings", [])):
            self.report({'WARNING'}, f"multimorph: {warning}")
        return {'FINISHED'}

    def execute(self, context):
        wm = context.window_manager

        def show(stage, fraction):
            wm.progress_update(fraction)

        job = self._job(context, show)
        if job is None:
            return {'CANCELLED'}
        wm.progress_begin(0.0, 1.0)
        try:
            job.run()
        finally:
            wm.progress_end()
        return self._finish(context, job)

    def invoke(self, context, event):
        if context.window is None:  # background: no event loop for a modal operator
            return self.execute(context)
        self._jobrun = self._job(context)
        if self._jobrun is None:
            return {'CANCELLED'}
        wm = context.window_manager
        wm.progress_begin(0.0, 1.0)
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        self._jobrun.start()
        return {'RUNNING_MODAL'}

    def modal(self, context, event):
        job = self._jobrun
        if event.type == 'ESC' and event.value == 'PRESS':
            job.cancelled = True
        if event.type != 'TIMER':
            return {'PASS_THROUGH'}
        if not job.done():
            context.window_manager.progress_update(job.fraction)
            context.workspace.status_text_set(
                f"multimorph: {job.stage} {100 * job.fraction:.0f} %" + ("  (cancelling)" if job.cancelled
                                                                         else "  (Esc cancels)"))
            return {'RUNNING_MODAL'}
        job.join()
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        context.workspace.status_text_set(None)
        return self._finish(context, job)


class MULTIMORPH_OT_blend_at_point(bpy.types.Operator):
    """Blend the active multimorph set at a point of its shape keys' polygon (sets the shape key values)"""
    bl_idname = "object.multimorph_blend_at_point"
    bl_label = "Blend at polygon point"
    bl_options = {'REGISTER', 'UNDO'}

    point: bpy.props.FloatVectorProperty(
        name="Point", size=2, default=(0.0, 1.0), subtype='XYZ',
        description="(x, y) in the unit polygon: shape key 0 (the Basis) at (0, 1), the others counter-clockwise")
    mode: bpy.props.EnumProperty(name="Mode", items=MODES, default='RELATIVE')
    coordinates: bpy.props.EnumProperty(name="Coordinates", items=COORDINATES, default='wachspress')

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == 'MESH'

    def invoke(self, context, event):
        # Start from the object's own settings (the panel's), so Redo tweaks them.
        settings = context.active_object.multimorph
        self.point, self.mode, self.coordinates = settings.point, settings.mode, settings.coordinates
        return self.execute(context)

    def execute(self, context):
        obj = context.active_object
        try:
            blending.set_members(obj)
            obj.multimorph.point, obj.multimorph.mode = self.point, self.mode
            obj.multimorph.coordinates = self.coordinates
            weights = blending.apply_point(obj, clamp=False)
        except blending.BlendError as e:
            self.report({'ERROR'}, f"multimorph: {e}")
            return {'CANCELLED'}
        obj.multimorph.message = ""
        names = [b.name for b in obj.data.shape_keys.key_blocks]
        self.report({'INFO'}, "multimorph: weights " + ", ".join(f"{n} {w:.3f}" for n, w in zip(names, weights)))
        return {'FINISHED'}


class MULTIMORPH_OT_import_set(bpy.types.Operator, ImportHelper):
    """Import a multimorph set (set.glb, or a glTF whose morph targets are the members) as one object
    with a shape key per member"""
    bl_idname = "import_scene.multimorph_set"
    bl_label = "Import multimorph set"
    bl_options = {'REGISTER', 'UNDO'}

    filename_ext = ".glb"
    filter_glob: bpy.props.StringProperty(default="*.glb;*.gltf", options={'HIDDEN'})
    y_up: bpy.props.BoolProperty(
        name="glTF Y up", default=True,
        description="Turn glTF's Y-up axes to Blender's Z-up, as Blender's glTF importer does (x, y, z) -> "
                    "(x, -z, y); off: the file's coordinates as they are")

    def execute(self, context):
        try:
            mm = module.load()
            s = mm.read_set(self.filepath)
        except module.ModuleMissing as e:
            self.report({'ERROR'}, f"multimorph: {e}")
            return {'CANCELLED'}
        except Exception as e:  # noqa: BLE001 -- the module's IoError and friends, as a report
            self.report({'ERROR'}, f"multimorph: {e}")
            return {'CANCELLED'}
        positions = s.positions
        if self.y_up:
            positions = np.stack([positions[..., 0], -positions[..., 2], positions[..., 1]], axis=-1)
        name = os.path.splitext(os.path.basename(self.filepath))[0]
        obj = meshes.set_object(context, name, s.names, s.faces, positions)
        for o in context.selected_objects:
            o.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        self.report({'INFO'}, f"multimorph: {obj.name}: {len(s.names)} shapes ({', '.join(s.names)}), "
                              f"{s.num_vertices} vertices")
        return {'FINISHED'}
