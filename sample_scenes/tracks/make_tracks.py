#!/usr/bin/env python3
"""Writes the project's own sample FAP tracks with fapmuscle's encoder:
  phrase.fap       "hello, nice to meet you" as visemes (FAP 1) with blended transitions
  expressions.fap  the six expressions (FAP 2) in turn, each ramping up and down
  lowlevel.fap     jaw, lips, brows, eyelids, eyeballs and head (low-level FAPs)
Usage: PYTHONPATH=addon sample_scenes/tracks/make_tracks.py [OUTDIR] (default: this folder).
Deterministic."""

import math
import sys
from pathlib import Path

import numpy as np

from fapmuscle.core import _core

FPS = 25
TABLE = {row["name"]: row["number"] for row in _core.fap_table()}

# (viseme, duration in frames) for "hello, nice to meet you": h-e-l-o | n-ai-s | t-u | m-i-t | j-u
PHRASE = [(0, 6), (11, 4), (8, 3), (13, 5), (0, 3), (8, 3), (10, 5), (7, 4), (4, 3), (14, 4),
          (1, 3), (12, 4), (4, 3), (12, 3), (14, 6), (0, 8)]


def empty(frames):
    return (np.zeros((frames, 68)), np.zeros((frames, 68), dtype=bool), np.zeros((frames, 3)),
            np.zeros((frames, 4)))


def phrase_track():
    frames = sum(d for _, d in PHRASE)
    values, mask, vis, expr = empty(frames)
    f = 0
    for i, (v, dur) in enumerate(PHRASE):
        nxt = PHRASE[i + 1][0] if i + 1 < len(PHRASE) else v
        for t in range(dur):
            # blend from this viseme toward the next over the segment's second half (0..63 scale:
            # 63 = all select1)
            w = 1.0 if t < dur / 2 else 1.0 - (t - dur / 2) / dur
            vis[f] = (v, nxt, round(63 * w))
            mask[f, 0] = True
            f += 1
    return _core.FapTrack(FPS, values, mask=mask, viseme=vis, expression=expr, name="phrase.fap")


def expressions_track(hold=20, ramp=8):
    per = 2 * ramp + hold
    frames = 6 * per + ramp
    values, mask, vis, expr = empty(frames)
    mask[:, 1] = True
    for e in range(1, 7):
        for t in range(per):
            f = (e - 1) * per + t
            up = min(1.0, t / ramp, (per - t) / ramp)
            expr[f] = (e, round(63 * up), 0, 0)
    return _core.FapTrack(FPS, values, mask=mask, viseme=vis, expression=expr,
                          name="expressions.fap")


def lowlevel_track(frames=150):
    values, mask, vis, expr = empty(frames)
    t = np.arange(frames) / FPS

    def put(name, curve):
        values[:, TABLE[name] - 1] = np.round(curve)
        mask[:, TABLE[name] - 1] = True

    def bump(center, width):  # a smooth 0..1..0 pulse around `center` seconds
        return np.exp(-0.5 * ((t - center) / width) ** 2)

    put("open_jaw", 500 * bump(0.8, 0.3))
    put("stretch_l_cornerlip", 250 * bump(1.6, 0.25))
    put("stretch_r_cornerlip", 250 * bump(1.6, 0.25))
    put("raise_l_cornerlip", 200 * bump(1.6, 0.25))
    put("raise_r_cornerlip", 200 * bump(1.6, 0.25))
    put("lower_t_midlip", -150 * bump(2.2, 0.2))
    put("raise_b_midlip", -300 * bump(2.2, 0.2))
    for side in "lr":
        put(f"raise_{side}_i_eyebrow", 400 * bump(2.9, 0.3))
        put(f"raise_{side}_m_eyebrow", 450 * bump(2.9, 0.3))
        put(f"raise_{side}_o_eyebrow", 350 * bump(2.9, 0.3))
        # a blink at 3.6 s, upper lid travels one iris diameter
        put(f"close_t_{side}_eyelid", 1000 * bump(3.6, 0.08))
        put(f"close_b_{side}_eyelid", 150 * bump(3.6, 0.08))
        put(f"yaw_{side}_eyeball", 40000 * np.sin(2 * math.pi * (t - 4.0) / 2.0) * (t > 4.0))
    put("head_yaw", 1200 * np.sin(2 * math.pi * t / 6.0))
    put("head_pitch", 600 * bump(5.0, 0.5))
    put("head_roll", -500 * bump(5.5, 0.4))
    return _core.FapTrack(FPS, values, mask=mask, viseme=vis, expression=expr, name="lowlevel.fap")


def main():
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent
    out.mkdir(parents=True, exist_ok=True)
    for name, make in (("phrase.fap", phrase_track), ("expressions.fap", expressions_track),
                       ("lowlevel.fap", lowlevel_track)):
        _core.write_fap(make(), str(out / name))
        print(f"wrote {out / name}")


if __name__ == "__main__":
    main()
