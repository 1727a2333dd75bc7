"""The add-on enables from the checkout and its native module imports inside Blender."""

import sys

import bpy


def test_native_module_imports_in_blender():
    from fapmuscle.core import _core

    assert _core.NUM_FAPS == 68
    built = _core.PYTHON_VERSION.split(".")[:2]
    assert built == [str(sys.version_info.major), str(sys.version_info.minor)], built
    assert len(_core.fap_table()) == 68


def test_addon_is_enabled():
    assert "fapmuscle" in bpy.context.preferences.addons.keys()
