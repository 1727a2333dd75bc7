"""How closely `align` recovers `say`'s own phoneme starts (docs/speech.md, Alignment): each line
is said and aligned in a process of its own, as the command line runs them (espeak-ng keeps
state between syntheses), and the start errors of every phoneme are summed up.

PYTHONPATH=addon /usr/bin/python3 sample_scenes/align_precision.py [--misses] [--jobs 2]
    [--voices en:175,en-us:175,en:240,en-us:300]
"""

import argparse
import concurrent.futures
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from fapmuscle.errors import FapmuscleError
from fapmuscle.speech import align, say, wav

TOLERANCE = 0.04  # seconds: the bound on an aligned start
LINES = [
    "Peter Piper picked a peck of pickled peppers. Maybe the baby bumped the moped.",
    "The quick brown fox jumps over the lazy dog, while we watch from the window.",
    "She sells sea shells by the sea shore, and the shells she sells are surely seashells.",
    "How much wood would a woodchuck chuck if a woodchuck could chuck wood?",
    "Good morning. Please remember to bring your umbrella, because it might rain later today.",
    "Thirty three thousand feathers on a thrush's throat.",
    "Judge Gorman gave the jury a vivid account of the robbery at the bank.",
    "We were away a year ago.",
]


def one(line, voice, rate):
    """(symbol, previous symbol, say's start, say's end, aligned start) per phoneme, or the
    error `align` gave."""
    spoken = say.speak(line, voice, rate)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "line.wav"
        wav.write(path, spoken.utterance.samples, spoken.utterance.rate)
        try:
            aligned = align.align(path, line, voice)
        except FapmuscleError as exc:
            return {"error": str(exc)}
    said = [s for s in spoken.segments.items if s.viseme]
    found = [s for s in aligned.segments.items if s.viseme]
    return {"rows": [(a.symbol, said[i - 1].symbol if i else "", a.start, a.end, b.start)
                     for i, (a, b) in enumerate(zip(said, found))]}


def _run(case):
    proc = subprocess.run([sys.executable, __file__, "--one", json.dumps(case)],
                          capture_output=True, text=True)
    return case, json.loads(proc.stdout) if proc.returncode == 0 else {"error": proc.stderr}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--voices", default="en:175,en-us:175,en:240,en-us:300")
    ap.add_argument("--misses", action="store_true", help="list every start off by more")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--one", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one:
        print(json.dumps(one(*json.loads(args.one))))
        return
    cases = [(line, v, int(r)) for v, r in (c.split(":") for c in args.voices.split(","))
             for line in LINES]
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(_run, cases))
    errors, shares = [], []
    for (line, voice, rate), res in results:
        name = f"{voice} {rate} wpm, {line[:30]}..."
        if "error" in res:
            print(f"{name}: not aligned: {res['error'].strip().splitlines()[-1]}")
            continue
        err = np.array([found - start for _, _, start, _, found in res["rows"]])
        errors += list(err)
        shares.append(np.mean(np.abs(err) <= TOLERANCE))
        print(f"{name}: {len(err)} starts, median {1000 * np.median(np.abs(err)):.0f} ms, "
              f"{shares[-1]:.0%} within {1000 * TOLERANCE:.0f} ms, worst "
              f"{1000 * np.abs(err).max():.0f} ms")
        for symbol, before, start, end, found in res["rows"] if args.misses else ():
            if abs(found - start) > TOLERANCE:
                print(f"    {before}->{symbol} at {start:.3f} s ({1000 * (end - start):.0f} ms "
                      f"long): {1000 * (found - start):+.0f} ms")
    err = np.abs(errors)
    print(f"all: {len(err)} starts of {len(shares)} lines, median {1000 * np.median(err):.1f} ms, "
          f"90th/99th percentile {1000 * np.percentile(err, 90):.0f}/"
          f"{1000 * np.percentile(err, 99):.0f} ms, worst {1000 * err.max():.0f} ms; "
          f"{np.mean(err <= TOLERANCE):.1%} within {1000 * TOLERANCE:.0f} ms "
          f"({min(shares):.0%}-{max(shares):.0%} a line, {sum(s == 1 for s in shares)} lines all)")


if __name__ == "__main__":
    main()
