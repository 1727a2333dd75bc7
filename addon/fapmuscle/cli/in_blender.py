"""Inside Blender: enable the add-on (on PYTHONPATH, which blender_run sets) and run
fapmuscle.blender.jobs.NAME.main(), or main() of a script file when NAME is a path ending in .py
(the project's sample-scene scripts; their folder is on PYTHONPATH too).
Lines the job prints with the prefix `FAPMUSCLE-OUT: ` are passed through to the user."""

import importlib
import importlib.util
import json
import os
import sys
import traceback
from pathlib import Path

import addon_utils

name, kwargs = sys.argv[sys.argv.index("--") + 1:][:2]
failures = []
if addon_utils.enable("fapmuscle", default_set=True, handle_error=failures.append) is None:
    cause = f": {failures[-1]}" if failures else ""
    where = os.environ.get("PYTHONPATH", "")
    print(f"FAPMUSCLE-ERROR: the fapmuscle add-on could not be enabled from {where}{cause}")
    sys.exit(2)

from fapmuscle.errors import FapmuscleError  # noqa: E402



def load(name):
    if not name.endswith(".py"):
        return importlib.import_module(f"fapmuscle.blender.jobs.{name}")
    spec = importlib.util.spec_from_file_location(Path(name).stem, name)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


try:
    load(name).main(**json.loads(kwargs))
except FapmuscleError as exc:
    print(f"FAPMUSCLE-ERROR: {exc}")
    sys.exit(2)
except Exception:
    traceback.print_exc()
    sys.exit(1)
