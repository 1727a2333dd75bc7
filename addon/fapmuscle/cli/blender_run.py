"""Runs a job inside headless Blender: `run_job(name, **kwargs)` starts
`blender -b --factory-startup --python-exit-code 1 --python in_blender.py -- NAME JSON`, which enables
the add-on (imported from where this package was, through PYTHONPATH) and calls
fapmuscle.blender.jobs.NAME.main(**kwargs).
A FapmuscleError inside Blender comes back as one (exit status 2 there)."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import fapmuscle

from ..errors import FapmuscleError
from ..python_env import clean_environment

HERE = Path(__file__).resolve().parent
# Blender's Python imports the add-on from the folder this Python imported it from.
PACKAGE_PARENT = Path(fapmuscle.__file__).resolve().parent.parent
ERROR_TAG = "FAPMUSCLE-ERROR: "
PROGRESS_TAG = "FAPMUSCLE-PROGRESS: "  # shown while the job runs (see jobs.progress)


def blender_binary():
    exe = os.environ.get("FAPMUSCLE_BLENDER") or shutil.which("blender")
    if not exe:
        raise FapmuscleError("Blender is not installed (apt-get install blender, or set FAPMUSCLE_BLENDER)")
    return exe


def run_blender(args, paths=()):
    """Blender headless with `args`, in an environment without another Python's settings (its
    own Python would load that one's standard library) and with this package and `paths` (a
    script's own folder, for its sibling modules) on PYTHONPATH: the CompletedProcess, output
    merged. Progress lines a job prints (PROGRESS_TAG) reach stderr as they come; Ctrl+C stops
    Blender before it writes anything and raises KeyboardInterrupt."""
    cmd = [blender_binary(), "-b", "--factory-startup", "--python-exit-code", "1", *args]
    env = clean_environment()
    env["PYTHONPATH"] = os.pathsep.join(str(p) for p in (PACKAGE_PARENT, *paths))
    lines = []
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          env=env) as proc:
        try:
            for line in proc.stdout:
                lines.append(line)
                if line.startswith(PROGRESS_TAG):
                    sys.stderr.write(line[len(PROGRESS_TAG):])
                    sys.stderr.flush()
        except KeyboardInterrupt:
            proc.terminate()
            proc.wait()
            raise
    return subprocess.CompletedProcess(cmd, proc.returncode, stdout="".join(lines))


def run_job(name, quiet=True, **kwargs):
    """fapmuscle.blender.jobs.NAME.main(**kwargs) in Blender, or main() of the script NAME.py."""
    paths = [Path(name).parent] if name.endswith(".py") else []
    proc = run_blender(["--python", str(HERE / "in_blender.py"), "--", name, json.dumps(kwargs)],
                       paths)
    return _finish(proc, name, quiet)


def _finish(proc, name, quiet):
    errors = [l[len(ERROR_TAG):] for l in proc.stdout.splitlines() if l.startswith(ERROR_TAG)]
    if errors:
        raise FapmuscleError(errors[-1])
    if proc.returncode != 0:
        sys.stderr.write(proc.stdout)
        raise FapmuscleError(f"Blender job '{name}' failed (exit status {proc.returncode}); its log is above")
    if not quiet:
        sys.stdout.write(proc.stdout)
    for line in proc.stdout.splitlines():
        if line.startswith("FAPMUSCLE-OUT: "):
            print(line[len("FAPMUSCLE-OUT: "):])
    return 0



def run_script(script, **kwargs):
    """Run main(**kwargs) of one of the project's Blender scripts, as run_job does for jobs."""
    return run_job(str(Path(script).resolve()), **kwargs)
