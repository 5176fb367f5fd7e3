"""multimorph: multimorphing of closed triangle meshes, with NumPy arrays.

Meshes are ``(V, F)`` pairs: ``V`` float64 of shape (n, 3), ``F`` int32 or int64 of shape (m, 3),
counter-clockwise seen from outside. The pipeline::

    import multimorph as mm
    meshes = [mm.make_shape(name) for name in ("cube", "cylinder", "sphere")]
    s = mm.make_compatible(meshes, names=["cube", "cylinder", "sphere"], grid="ico:4")
    V = mm.blend(s, mm.polygon_weights(3, (0.1, 0.2)))
    image = mm.render(V, s.faces)          # (H, W, 3) uint8
    mm.write_image("blend.png", image)

Errors keep the library's types: InvalidInput (a ValueError), IoError (an OSError),
TopologyError (a ValueError), SolverError (a RuntimeError), all subclasses of multimorph.Error.
"""

from ._multimorph import (
    Animation,
    Blender,
    CompatibleSet,
    Error,
    InvalidInput,
    IoError,
    SolverError,
    TopologyError,
    __version__,
    analyze,
    blend,
    check_sphere_map,
    csv_weights,
    encode_mesh,
    encode_png,
    encode_set,
    format_settings,
    glyphs,
    make_compatible,
    make_shape,
    parse_settings,
    polygon_weights,
    polyhedron_weights,
    read_mesh,
    read_set,
    read_settings,
    readable_formats,
    render,
    shape_names,
    sphere_map,
    tetra_weights,
    writable_formats,
    write_animation,
    write_image,
    write_mesh,
    write_set,
    write_settings,
)

__all__ = [
    "Animation",
    "Blender",
    "CompatibleSet",
    "Error",
    "InvalidInput",
    "IoError",
    "SolverError",
    "TopologyError",
    "__version__",
    "analyze",
    "blend",
    "check_sphere_map",
    "csv_weights",
    "encode_mesh",
    "encode_png",
    "encode_set",
    "format_settings",
    "glyphs",
    "make_compatible",
    "make_shape",
    "parse_settings",
    "polygon_weights",
    "polyhedron_weights",
    "read_mesh",
    "read_set",
    "read_settings",
    "readable_formats",
    "render",
    "shape_names",
    "sphere_map",
    "tetra_weights",
    "writable_formats",
    "write_animation",
    "write_image",
    "write_mesh",
    "write_set",
    "write_settings",
]
