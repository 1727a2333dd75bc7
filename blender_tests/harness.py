"""Runs inside Blender: enables the add-on (run.py puts it, these tests' folder and the sample
scenes on PYTHONPATH), then runs each test_* function of one test file. A test passes when it
returns, is skipped when it raises Skip."""

import importlib.util
import os
import sys
import time
import traceback
from pathlib import Path

import addon_utils
import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
test_file, pattern = Path(argv[0]), (argv[1] if len(argv) > 1 else "")

mod = addon_utils.enable("fapmuscle", default_set=True, handle_error=None)
if mod is None:
    raise SystemExit("harness: the fapmuscle add-on could not be enabled from PYTHONPATH "
                     + os.environ.get("PYTHONPATH", ""))

from support import Skip  # noqa: E402  (blender_tests/support.py)

spec = importlib.util.spec_from_file_location(test_file.stem, test_file)
tests = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tests)

passed = failed = 0
for name in sorted(n for n in dir(tests) if n.startswith("test_") and pattern in n):
    bpy.ops.wm.read_homefile(use_empty=True)
    t0 = time.perf_counter()
    try:
        getattr(tests, name)()
    except Skip as exc:
        print(f"SKIP {test_file.stem}::{name}: {exc}")
        continue
    except Exception:
        failed += 1
        print(f"FAIL {test_file.stem}::{name}")
        traceback.print_exc()
        continue
    passed += 1
    print(f"PASS {test_file.stem}::{name} ({time.perf_counter() - t0:.1f}s)")
print(f"HARNESS {passed} passed, {failed} failed")
