"""The add-on's UI: Object > multimorph, File > Import, and the sidebar tab "multimorph"."""

import bpy


class MULTIMORPH_MT_object(bpy.types.Menu):
    bl_idname = "MULTIMORPH_MT_object"
    bl_label = "multimorph"

    def draw(self, context):
        layout = self.layout
        layout.operator("object.multimorph_make_compatible")
        layout.operator("object.multimorph_blend_at_point")
        layout.operator("import_scene.multimorph_set")


def draw_object_menu(self, context):
    self.layout.separator()
    self.layout.menu(MULTIMORPH_MT_object.bl_idname)


def draw_import_menu(self, context):
    self.layout.operator("import_scene.multimorph_set", text="multimorph set (.glb)")


class MULTIMORPH_PT_blend(bpy.types.Panel):
    bl_label = "multimorph"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "multimorph"

    def draw(self, context):
        layout = self.layout
        obj = context.active_object
        keys = obj.data.shape_keys if obj is not None and obj.type == 'MESH' else None
        if keys is None or len(keys.key_blocks) < 2:
            layout.label(text="Select two or more closed meshes:")
            layout.operator("object.multimorph_make_compatible")
            layout.operator("import_scene.multimorph_set")
            return
        settings = obj.multimorph
        blocks = keys.key_blocks
        layout.label(text=f"Blend at polygon point ({len(blocks)}-gon)")
        layout.prop(settings, "point")
        layout.prop(settings, "mode")
        layout.prop(settings, "coordinates")
        if settings.message:
            layout.label(text=settings.message, icon='ERROR')
        col = layout.column(align=True)
        col.label(text=f"{blocks[0].name} (Basis, at the top)")
        for block in blocks[1:]:
            col.prop(block, "value", text=block.name)
        layout.operator("object.multimorph_blend_at_point")
