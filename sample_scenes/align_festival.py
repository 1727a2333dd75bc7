"""How closely `align` recovers the phone starts of another synthesiser, whose voice was trained
on a recorded speaker and whose phones are labelled as recorded speech is (a stop's closure
inside the stop): Festival with its HTS voice cmu_us_slt_arctic_hts (Debian's festival and
festvox-us-slt-hts, not needed by the project). Festival's phones are matched to the aligned
ones by their en-us phone (difflib), and the start errors summed up, stops apart
(docs/speech.md, Alignment).

PYTHONPATH=addon /usr/bin/python3 sample_scenes/align_festival.py [--stops closure] [--voice en-us]
"""

import argparse
import difflib
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from align_precision import LINES, TOLERANCE
from fapmuscle.errors import FapmuscleError
from fapmuscle.speech import align, phonemes

STOPS = {"P", "T", "K", "CH", "B", "D", "G", "JH"}
SCHEME = """(voice_cmu_us_slt_arctic_hts)
(set! utt (SynthText "{text}"))
(utt.save.wave utt "{path}" 'riff)
(mapcar (lambda (s) (format t "SEG %s %f\\n" (item.name s) (item.feat s "end")))
        (utt.relation.items utt 'Segment))
"""


def festival(text, path):
    """Festival's phones (en-us phone, start) but pauses, and its WAV at `path`."""
    out = subprocess.run(["festival", "-b", "/dev/stdin"], capture_output=True, text=True,
                         input=SCHEME.format(text=text.replace('"', ""), path=path)).stdout
    phones, start = [], 0.0
    for line in out.splitlines():
        if line.startswith("SEG "):
            _, name, end = line.split()
            phones.append((name.upper(), start))
            start = float(end)
    return [p for p in phones if p[0] != "PAU"]


def errors(line, voice, stops, tmp):
    """(festival phone, aligned start - festival's start) for the phones matched."""
    path = Path(tmp) / "line.wav"
    truth = festival(line, path)
    aligned = align.align(path, line, voice, stops=stops)
    found = [(phonemes.lookup(s.symbol)[0].arpabet.split()[0], s.start)
             for s in aligned.segments.items if s.viseme]
    match = difflib.SequenceMatcher(a=[t[0] for t in truth], b=[f[0] for f in found],
                                    autojunk=False)
    return [(truth[m.a + k][0], found[m.b + k][1] - truth[m.a + k][1])
            for m in match.get_matching_blocks() for k in range(m.size)]


def summary(name, err):
    err = np.abs(err)
    return (f"{name}: {len(err)} starts, median {1000 * np.median(err):.1f} ms, "
            f"{np.mean(err <= TOLERANCE):.1%} within {1000 * TOLERANCE:.0f} ms, "
            f"worst {1000 * err.max():.0f} ms")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stops", choices=align.STOPS, default=align.STOPS[0])
    ap.add_argument("--voice", default="en-us")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for line in LINES:
            try:
                rows += errors(line, args.voice, args.stops, tmp)
            except FapmuscleError as exc:
                print(f"{line[:30]}...: not aligned: {exc}")
    print(summary("all", [e for _, e in rows]))
    print(summary("stops", [e for p, e in rows if p in STOPS]))
    print(summary("other phones", [e for p, e in rows if p not in STOPS]))
    print(f"stops: signed median {1000 * np.median([e for p, e in rows if p in STOPS]):+.0f} ms")


if __name__ == "__main__":
    main()
