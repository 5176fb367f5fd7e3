"""Blend at a polygon point: the module's polygon weights of the object's N shape keys (the Basis
is member 0), written as relative shape key values so Blender's own mixing shows the blend."""

from . import meshes, module


class BlendError(Exception):
    """A blend that cannot be set (the message is for the user)."""


def set_members(obj):
    """The object's shape keys (Basis first), or BlendError if it is not a multimorph set."""
    keys = obj.data.shape_keys if obj is not None and obj.type == 'MESH' else None
    if keys is None or len(keys.key_blocks) < 2:
        raise BlendError(f"{obj.name if obj else 'no object'}: not a multimorph set (needs a Basis and at "
                         "least one shape key: run Make compatible or Import multimorph set)")
    blocks = keys.key_blocks
    for block in blocks[1:]:
        if block.relative_key != blocks[0]:
            raise BlendError(f"shape key {block.name} is relative to {block.relative_key.name}, not to the Basis "
                             f"{blocks[0].name}")
    return blocks


def apply_point(obj, *, clamp=False):
    """Sets the shape key values of `obj` for its settings' point, mode and coordinates.

    Returns the N weights. \\throw BlendError (outside the polygon unless clamp, module missing, ...).
    """
    blocks = set_members(obj)
    settings = obj.multimorph
    try:
        mm = module.load()
    except module.ModuleMissing as e:
        raise BlendError(str(e)) from None
    try:
        weights = mm.polygon_weights(len(blocks), tuple(settings.point), coordinates=settings.coordinates,
                                     clamp=clamp)
        values = meshes.relative_values(weights, settings.mode)
    except (mm.Error, meshes.InputError) as e:
        raise BlendError(str(e)) from None
    obj.data.shape_keys.use_relative = True
    if len(values) and abs(values).max() > 10:
        raise BlendError(f"shape key values up to {abs(values).max():.3g}: beyond Blender's range [-10, 10]")
    for block, value in zip(blocks[1:], values):
        # Blender clamps a value to its slider's range: widen it rather than lose the blend.
        block.slider_min = min(block.slider_min, float(value))
        block.slider_max = max(block.slider_max, float(value))
        block.value = float(value)
    blocks[0].value = 0.0
    return weights
