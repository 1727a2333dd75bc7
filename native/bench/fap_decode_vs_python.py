"""Native .fap decoder vs a plain Python parser of the same format, on a generated track.

Prints MB/s of each and their ratio (the target is >= 20x). Run: PYTHONPATH=addon
/usr/bin/python3 this.py [--frames N] (`make bench` does). The Python parser is a straightforward one (str.split, float), handling the same
format: header, '#' comments, 68/69-token masks, FAP 1/2 sub-fields, values held between frames.
"""

import argparse
import random
import time

import numpy as np

from fapmuscle.core import _core


def generated_track(frames, seed=12345):
    """A 2.1 track with every low-level FAP (3..68: 66 values) in every frame, integers."""
    rng = random.Random(seed)
    mask = " ".join(["0", "0"] + ["1"] * 66)
    lines = [f"2.1 bench.fap 25 {frames}"]
    for f in range(frames):
        lines.append(mask)
        lines.append(f"{f} " + " ".join(str(rng.randint(-600, 600)) for _ in range(66)))
    return "\n".join(lines) + "\n"


def python_decode(text):
    """Returns (fps, values) with values a list of 68-float lists (FAP i+1 at index i)."""
    lines = (ln.split("#", 1)[0].split() for ln in text.splitlines())
    lines = [tok for tok in lines if tok]
    header = lines[0]
    fps, nframes = float(header[-2]), int(header[-1])
    held = [0.0] * 68
    frames = []
    for i in range(1, len(lines), 2):
        mask_tok, vals = lines[i], lines[i + 1]
        if len(mask_tok) not in (68, 69):
            raise ValueError(f"line {i + 1}: mask has {len(mask_tok)} tokens, expected 68 or 69")
        mask = [t == "1" for t in mask_tok[:68]]
        low = sum(mask[2:])
        extra = len(vals) - 1 - low
        pos = 1
        if mask[0]:
            n = 4 if extra in (4, 5, 10) else 1
            pos += n
            extra -= n
        if mask[1]:
            pos += 6 if extra == 6 else 1
        row = held[:]
        for k in range(2, 68):
            if mask[k]:
                row[k] = float(vals[pos])
                pos += 1
        held = row
        frames.append(row)
    if len(frames) != nframes:
        raise ValueError(f"header says {nframes} frames, found {len(frames)}")
    return fps, frames


def best_of(n, fn):
    """Best CPU time of this thread over n runs: the machine may be shared, and both decoders
    run in the calling thread (the native one with the GIL released)."""
    best = float("inf")
    out = None
    for _ in range(n):
        t0 = time.thread_time()
        out = fn()
        best = min(best, time.thread_time() - t0)
    return best, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=100_000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    text = generated_track(args.frames)
    mb = len(text.encode()) / 1e6
    t_py, (_, py_frames) = best_of(max(1, args.repeat - 1), lambda: python_decode(text))
    t_nat, track = best_of(args.repeat, lambda: _core.decode_fap_text(text, "bench.fap"))
    # Both parsers must agree before their speeds mean anything.
    if not np.array_equal(np.asarray(py_frames), track.values):
        raise SystemExit("the Python and native decoders disagree")
    py_rate, nat_rate = mb / t_py, mb / t_nat
    print(f"track: {args.frames} frames x 66 FAPs, {mb:.1f} MB")
    print(f"python decoder: {py_rate:8.1f} MB/s ({t_py:.3f} s CPU)")
    print(f"native decoder: {nat_rate:8.1f} MB/s ({t_nat:.3f} s CPU)")
    print(f"ratio: {nat_rate / py_rate:.1f}x (target >= 20x)")


if __name__ == "__main__":
    main()
