"""Per-object settings of a multimorph set object: the point of its morphing polygon and how its
weights are read. Changing them re-blends at once (the sidebar's sliders move the shape)."""

import bpy

from . import blending

MODES = [
    ('RELATIVE', "Relative to base", "B + sum w_i (T_i - B): the base's own weight is ignored (eq. 5.2.1)"),
    ('AVERAGE', "Average", "sum w_i T_i / sum w_i (eq. 8.2.1)"),
    ('MEAN', "Mean", "the plain mean of the members; the point is ignored"),
]
COORDINATES = [
    ('wachspress', "Wachspress", "rational, smooth inside the polygon"),
    ('mean-value', "Mean value", "Floater's mean value coordinates"),
    ('discrete-harmonic', "Discrete harmonic", "cotangent weights (may be negative inside)"),
]


def _reblend(settings, context):
    obj = settings.id_data
    try:
        blending.apply_point(obj, clamp=True)
        settings.message = ""
    except blending.BlendError as e:
        settings.message = str(e)


class MultimorphBlendSettings(bpy.types.PropertyGroup):
    is_set: bpy.props.BoolProperty(
        name="multimorph set", description="Made by Make compatible or Import multimorph set", default=False)
    point: bpy.props.FloatVectorProperty(
        name="Point", size=2, default=(0.0, 1.0), soft_min=-1.0, soft_max=1.0, subtype='XYZ',
        description="A point (x, y) of the unit polygon of the object's shape keys: key 0 (the Basis) at "
                    "(0, 1), the others counter-clockwise", update=_reblend)
    mode: bpy.props.EnumProperty(name="Mode", items=MODES, default='RELATIVE', update=_reblend)
    coordinates: bpy.props.EnumProperty(name="Coordinates", items=COORDINATES, default='wachspress',
                                        update=_reblend)
    message: bpy.props.StringProperty(name="Message", description="Why the last blend failed")
