"""Foreign Python environments: what the command line strips before starting Blender, and that a
Blender verb works from an environment pointing at a bogus Python."""
import os
import subprocess
from pathlib import Path

from fapmuscle import python_env

ROOT = Path(__file__).resolve().parents[2]


def test_clean_environment_drops_python_settings_and_foreign_path(tmp_path):
    venv = tmp_path / "venv"
    (venv / "bin").mkdir(parents=True)
    (venv / "pyvenv.cfg").write_text("home = /usr/bin\n")
    conda = tmp_path / "conda"
    (conda / "bin").mkdir(parents=True)
    (conda / "conda-meta").mkdir()
    env = {"PATH": os.pathsep.join([str(tmp_path / "pyenv/versions/3.12/bin"), str(venv / "bin"),
                                    str(conda / "bin"), "/usr/bin", "/bin"]),
           "PYENV_ROOT": str(tmp_path / "pyenv"), "PYENV_VERSION": "3.12", "PYTHONHOME": "/x",
           "PYTHONPATH": "/y", "CONDA_PREFIX": str(conda), "VIRTUAL_ENV": str(venv),
           "HOME": str(tmp_path), "DISPLAY": ":1", "FAPMUSCLE_BLENDER": "blender"}
    clean = python_env.clean_environment(env)
    assert clean == {"PATH": os.pathsep.join(["/usr/bin", "/bin"]), "HOME": str(tmp_path),
                     "DISPLAY": ":1", "FAPMUSCLE_BLENDER": "blender"}
    named = dict(python_env.foreign_settings(env))
    assert named[f"PATH entry {venv / 'bin'}"] == "a virtual environment"
    assert named[f"PATH entry {conda / 'bin'}"] == "a conda environment"
    assert "PYENV_VERSION" in named and "PYTHONHOME" in named


def test_redirected_only_by_settings_that_move_the_library(tmp_path):
    home = {"HOME": str(tmp_path), "PYENV_ROOT": str(tmp_path / ".pyenv")}
    assert not python_env.redirected("/usr", dict(home, PYTHONPATH="/work/main/addon"))
    assert python_env.redirected("/usr", dict(home, PYTHONHOME="/usr"))
    assert python_env.redirected(str(tmp_path / ".pyenv/versions/3.11.7"), home)
    assert python_env.redirected("/usr", dict(home, PYTHONPATH="/opt/py/lib/python3.11"))


def test_blender_verb_runs_from_a_bogus_python_environment(tmp_path):
    """PYENV_VERSION, PYTHONHOME and PYTHONPATH bogus, and a pyenv Python's folder first on PATH
    (what pyenv's python3 gives the scripts it runs): the child Blender still finds numpy."""
    head, fp = tmp_path / "head.obj", tmp_path / "fp.json"
    fap = ROOT / "bin" / "fapmuscle"
    subprocess.run([str(fap), "sample-head", "--vertices", "2000", "--out", str(head),
                    "--fp-out", str(fp)], check=True, capture_output=True, timeout=300)
    # A pyenv Python of Blender's own version is the one whose library Blender would take.
    pyenv_python = next(Path.home().glob(".pyenv/versions/3.11*/bin"), tmp_path / "bogus/bin")
    env = dict(os.environ, PYENV_VERSION="bogus", PYTHONHOME=str(tmp_path / "bogus"),
               PYTHONPATH=str(tmp_path / "bogus/lib/python3.11"),
               PATH=f"{pyenv_python}{os.pathsep}{os.environ['PATH']}")
    r = subprocess.run([str(fap), "rig", str(head), "--out", str(tmp_path / "rig.blend"),
                        "--fp-file", str(fp)], env=env, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr + r.stdout
    assert (tmp_path / "rig.blend").exists()
