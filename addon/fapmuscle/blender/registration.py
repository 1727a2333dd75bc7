"""Registers every bpy class of the add-on. Each module of this package that defines `CLASSES`
is registered, in order of its `REGISTER_ORDER` (default 50; property groups use lower numbers so
that operators and panels can refer to them), and may define register_extra()/unregister_extra()
for menus and properties on Blender's own types."""

import importlib
import pkgutil

import bpy

_loaded = []


def _modules():
    pkg = importlib.import_module(__package__)
    mods = []
    for info in pkgutil.iter_modules(pkg.__path__):
        mod = importlib.import_module(f"{__package__}.{info.name}")
        if hasattr(mod, "CLASSES"):
            mods.append(mod)
    return sorted(mods, key=lambda m: (getattr(m, "REGISTER_ORDER", 50), m.__name__))


def register():
    _loaded.clear()
    for mod in _modules():
        for cls in mod.CLASSES:
            bpy.utils.register_class(cls)
        if hasattr(mod, "register_extra"):
            mod.register_extra()
        _loaded.append(mod)


def unregister():
    for mod in reversed(_loaded):
        if hasattr(mod, "unregister_extra"):
            mod.unregister_extra()
        for cls in reversed(mod.CLASSES):
            bpy.utils.unregister_class(cls)
    _loaded.clear()
