"""Loads the native module `_core` and says plainly what to do when it cannot."""

import importlib
import sys


class NativeModuleError(ImportError):
    pass


def _environment_cause():
    """Advice naming the foreign Python settings that redirected this Python, or None."""
    from .python_env import foreign_settings, redirected

    if not redirected(sys.prefix):
        return None
    found = foreign_settings()
    named = "; ".join(f"{k} ({why})" for k, why in found)
    return (f"Its standard library comes from {sys.prefix}: the environment Blender was started "
            f"from holds another Python's settings: {named}. Start Blender without them (from a "
            "plain shell, or `env -u PYTHONHOME -u PYTHONPATH -u PYENV_VERSION blender`); "
            "bin/fapmuscle does this itself.")


def _load():
    try:
        importlib.import_module("numpy")  # the module's arrays need it: a missing numpy says so
        return importlib.import_module(__package__ + "._core")
    except ImportError as exc:
        here = sys.version_info
        advice = _environment_cause() or (
            "Build it for this Python with `make build` in the fapmuscle checkout (it must match "
            "the Python Blender runs), then restart Blender.")
        raise NativeModuleError(
            "fapmuscle: the native module _core could not be loaded into Python "
            f"{here.major}.{here.minor} ({exc}). {advice}") from exc


_core = _load()
