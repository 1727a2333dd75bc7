"""Inside Blender: enable the add-on from the checkout and run fapmuscle.blender.jobs.NAME.main(),
or main() of a script file when NAME is a path ending in .py (the project's sample-scene scripts).
Lines the job prints with the prefix `FAPMUSCLE-OUT: ` are passed through to the user."""

import importlib
import importlib.util
import json
import sys
import traceback
from pathlib import Path

import addon_utils

ADDON_PARENT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ADDON_PARENT))
name, kwargs = sys.argv[sys.argv.index("--") + 1:][:2]
failures = []
if addon_utils.enable("fapmuscle", default_set=True, handle_error=failures.append) is None:
    cause = f": {failures[-1]}" if failures else ""
    print(f"FAPMUSCLE-ERROR: the fapmuscle add-on could not be enabled from {ADDON_PARENT}{cause}")
    sys.exit(2)

from fapmuscle.errors import FapmuscleError  # noqa: E402



def load(name):
    if not name.endswith(".py"):
        return importlib.import_module(f"fapmuscle.blender.jobs.{name}")
    sys.path.insert(0, str(Path(name).parent))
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
