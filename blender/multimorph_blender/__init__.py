"""multimorph in Blender: make selected closed meshes compatible (one object with a shape key per
input), blend them at a point of their morphing polygon, and import a multimorph set.glb.

The work is done by the `multimorph` Python module (python/ in the multimorph repository), found by
a plain import or in the folder set in this add-on's preferences (module.py).
"""

bl_info = {
    "name": "multimorph",
    "author": "multimorph authors",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Object > multimorph; View3D > Sidebar > multimorph; File > Import",
    "description": "Multimorphing of closed triangle meshes: compatible remeshes as shape keys, "
                   "polygon blends, set.glb import",
    "category": "Object",
}

import bpy

from . import operators, panels, properties
from .module import MultimorphPreferences

_classes = (
    MultimorphPreferences,
    properties.MultimorphBlendSettings,
    operators.MULTIMORPH_OT_make_compatible,
    operators.MULTIMORPH_OT_blend_at_point,
    operators.MULTIMORPH_OT_import_set,
    panels.MULTIMORPH_MT_object,
    panels.MULTIMORPH_PT_blend,
)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Object.multimorph = bpy.props.PointerProperty(type=properties.MultimorphBlendSettings)
    bpy.types.VIEW3D_MT_object.append(panels.draw_object_menu)
    bpy.types.TOPBAR_MT_file_import.append(panels.draw_import_menu)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(panels.draw_import_menu)
    bpy.types.VIEW3D_MT_object.remove(panels.draw_object_menu)
    del bpy.types.Object.multimorph
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
