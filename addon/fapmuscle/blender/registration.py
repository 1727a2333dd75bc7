"""Registers every bpy class of the add-on. Modules list their classes in `CLASSES` and may
define register_extra()/unregister_extra() for menus and properties on Blender's types."""

import importlib

import bpy

# Order matters: property groups before the operators and panels that use them.
MODULES = []

_loaded = []


def register():
    _loaded.clear()
    for name in MODULES:
        mod = importlib.import_module(f"{__package__}.{name}")
        for cls in getattr(mod, "CLASSES", ()):
            bpy.utils.register_class(cls)
        if hasattr(mod, "register_extra"):
            mod.register_extra()
        _loaded.append(mod)


def unregister():
    for mod in reversed(_loaded):
        if hasattr(mod, "unregister_extra"):
            mod.unregister_extra()
        for cls in reversed(getattr(mod, "CLASSES", ())):
            bpy.utils.unregister_class(cls)
    _loaded.clear()
