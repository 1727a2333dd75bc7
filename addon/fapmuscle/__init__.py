"""fapmuscle: animate any 3D face from MPEG-4 FAP streams with a subdivided muscle model.

Importing this package needs neither bpy nor the native module, so that plain python3 can use
its non-Blender parts (fapmuscle.core, fapmuscle.cli). Blender calls register()."""

bl_info = {
    "name": "FAP Muscle",
    "author": "fapmuscle developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > FAP Muscle; File > Import/Export > MPEG-4 FAP (.fap)",
    "description": "MPEG-4 FAP facial animation with subdivided muscles and skin energy",
    "category": "Animation",
}


def register():
    from . import core  # noqa: F401  first, so that a missing numpy or _core says why
    from .blender import registration

    registration.register()


def unregister():
    from .blender import registration

    registration.unregister()
