"""Loads the native module `_core` and says plainly what to do when it cannot."""

import importlib
import sys


class NativeModuleError(ImportError):
    pass


def _load():
    try:
        return importlib.import_module(__package__ + "._core")
    except ImportError as exc:
        here = sys.version_info
        raise NativeModuleError(
            "fapmuscle: the native module _core could not be loaded into Python "
            f"{here.major}.{here.minor} ({exc}). Build it for this Python with `make build` in the "
            "fapmuscle checkout (it must match the Python Blender runs), then restart Blender."
        ) from exc


_core = _load()
