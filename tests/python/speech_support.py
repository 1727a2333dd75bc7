"""Helpers of the speech tests: running say/align, and measuring a track on the sample head."""

import functools
import json
import subprocess
from pathlib import Path

import numpy as np

from rig_support import head, rig_for

ROOT = Path(__file__).resolve().parents[2]
HEAD = (2500, None)
SENTENCES = [
    "Peter Piper picked a peck of pickled peppers. Maybe the baby bumped the moped.",
    "The quick brown fox jumps over the lazy dog, while we watch from the window.",
]


def run(verb, *args):
    return subprocess.run([str(ROOT / "bin" / "fapmuscle"), verb, *map(str, args)],
                          capture_output=True, text=True, timeout=300)


@functools.lru_cache(maxsize=None)
def say(tmp, text, *options):
    """(track path, wav path, report) of `say` with these options, made once per session."""
    tmp = Path(tmp)
    stem = tmp / f"say{abs(hash((text, options)))}"
    r = run("say", text, "--out", f"{stem}.fap", "--wav", f"{stem}.wav", "--json",
            f"{stem}.json", *options)
    assert r.returncode == 0, r.stderr
    return Path(f"{stem}.fap"), Path(f"{stem}.wav"), json.loads(Path(f"{stem}.json").read_text())


def lip_gap_and_jaw(core, track_path):
    """Per frame: inner-lip distance 2.2-2.3 and the jaw's drop at 2.1, both in MNS0."""
    h, rig = head(*HEAD), rig_for(HEAD)
    track = core.decode_fap(str(track_path))
    skin = rig.evaluate_track(track)
    fp = {k: h.feature_points[k]["vertex"] for k in ("2.1", "2.2", "2.3")}
    mns0 = rig.fapu["MNS"] * 1024
    gap = np.linalg.norm(skin[:, fp["2.2"]] - skin[:, fp["2.3"]], axis=1) / mns0
    jaw = (h.skin_vertices[fp["2.1"], 2] - skin[:, fp["2.1"], 2]) / mns0
    return track, gap, jaw
