"""Settings of another Python installation (pyenv, conda, a venv, PYTHONHOME/PYTHONPATH) that a
Blender started from them inherits: its own Python then loads that installation's standard
library instead of the one it was built with, and numpy and the native module go missing.
`clean_environment()` is what the command line starts Blender with; `foreign_settings()` names
the settings for the add-on's load error. Plain Python: no bpy, no numpy."""

import os
from pathlib import Path

# Variables that point an embedded Python at another installation.
PYTHON_VARIABLES = ("PYTHONHOME", "PYTHONPATH", "PYTHONSTARTUP", "PYTHONUSERBASE",
                    "PYTHONEXECUTABLE", "VIRTUAL_ENV")
PREFIXES = ("PYENV_", "_PYENV_", "CONDA_", "_CONDA_")


def _pyenv_roots(environ):
    roots = [environ.get("PYENV_ROOT"), environ.get("HOME") and str(Path(environ["HOME"]) / ".pyenv")]
    return [Path(r) for r in roots if r]


def _foreign_path_entry(entry, environ):
    """Why a PATH folder holds another Python (an embedded Python searches PATH for its home),
    or None."""
    if not entry:
        return None
    d = Path(entry)
    for root in _pyenv_roots(environ):
        if d == root or root in d.parents:
            return "a pyenv folder"
    env_root = d.parent
    if (env_root / "pyvenv.cfg").is_file():
        return "a virtual environment"
    if (env_root / "conda-meta").is_dir():
        return "a conda environment"
    return None


def foreign_settings(environ=None):
    """[(setting, why)] of the foreign Python settings in `environ` (default os.environ)."""
    environ = os.environ if environ is None else environ
    found = [(k, "points Python at another installation") for k in sorted(environ)
             if k in PYTHON_VARIABLES or k.startswith(PREFIXES)]
    for entry in environ.get("PATH", "").split(os.pathsep):
        why = _foreign_path_entry(entry, environ)
        if why:
            found.append((f"PATH entry {entry}", why))
    return found


def redirected(prefix, environ=None):
    """Whether a Python whose standard library is at `prefix` was pointed away from its own by
    these settings: PYTHONHOME set, another Python's library on PYTHONPATH, or the library
    inside a foreign folder."""
    environ = os.environ if environ is None else environ
    other_library = any("/lib/python" in e for e in environ.get("PYTHONPATH", "").split(os.pathsep))
    return ("PYTHONHOME" in environ or other_library
            or _foreign_path_entry(str(Path(prefix) / "bin"), environ) is not None)


def clean_environment(environ=None):
    """A copy of `environ` without the foreign Python settings, for starting Blender."""
    environ = os.environ if environ is None else environ
    clean = {k: v for k, v in environ.items()
             if not (k in PYTHON_VARIABLES or k.startswith(PREFIXES))}
    if "PATH" in clean:
        entries = clean["PATH"].split(os.pathsep)
        clean["PATH"] = os.pathsep.join(e for e in entries if not _foreign_path_entry(e, environ))
    return clean
