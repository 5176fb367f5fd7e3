"""Finding the `multimorph` Python module: a plain import first (installed with `cmake --install`,
or on PYTHONPATH), else the folder set in the add-on's preferences."""

import importlib
import os
import sys

import bpy


class ModuleMissing(Exception):
    """The multimorph module cannot be imported; the message says what to do."""


class MultimorphPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    module_path: bpy.props.StringProperty(
        name="multimorph module folder",
        description="Folder holding the multimorph Python package (e.g. build/release/python of a "
                    "multimorph build, or the dist-packages folder `cmake --install` wrote); "
                    "used when a plain `import multimorph` fails",
        subtype='DIR_PATH',
    )

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "module_path")
        try:
            mm = load()
            layout.label(text=f"multimorph {mm.__version__} from {os.path.dirname(mm.__file__)}",
                         icon='CHECKMARK')
        except ModuleMissing as e:
            layout.label(text=str(e), icon='ERROR')


def _preferences():
    addon = bpy.context.preferences.addons.get(__package__)
    return addon.preferences if addon else None


def _search_folder(path):
    """The folder to put on sys.path for `path`: the package's parent if `path` is the package."""
    path = os.path.abspath(bpy.path.abspath(path))
    if os.path.isfile(os.path.join(path, "__init__.py")) and os.path.basename(path) == "multimorph":
        return os.path.dirname(path)
    return path


def load():
    """The multimorph module. \\throw ModuleMissing with advice when neither way finds it."""
    try:
        return importlib.import_module("multimorph")
    except ImportError as plain:
        first_error = plain
    prefs = _preferences()
    folder = _search_folder(prefs.module_path) if prefs and prefs.module_path else ""
    if not folder:
        raise ModuleMissing(
            f"the multimorph Python module was not found ({first_error}): set its folder (e.g. "
            "build/release/python) in Preferences > Add-ons > multimorph, or install it with "
            "cmake --install")
    if not os.path.isdir(os.path.join(folder, "multimorph")):
        raise ModuleMissing(f"no multimorph package in {folder} (the add-on preferences' folder)")
    if folder not in sys.path:
        sys.path.insert(0, folder)
    try:
        return importlib.import_module("multimorph")
    except ImportError as e:
        # A module built for another Python (Blender's is sys.version) fails here.
        raise ModuleMissing(f"multimorph in {folder} does not load into Blender's Python "
                            f"{sys.version.split()[0]}: {e}") from None
