"""Convert an MPEG-4 FAP track to a Live Link Face CSV recording.

bin/fapmuscle fap2arkit TRACK.fap --out CAPTURE.csv

Each frame's 52 ARKit weights, in 0..1, are fitted to its FAP values by bounded least squares
through the ARKit table (docs/arkit.md). FAPs 48-50 become the head rotation columns and the
eyeball FAPs the eye rotation columns (radians). The CSV has Live Link Face's layout: Timecode
(HH:MM:SS:FF.mmm from 00:00:00:00), BlendShapeCount, the 52 shapes, the 9 rotations. FAPs no
shape moves, visemes and expressions are not written (a note says so). A bad track is refused,
naming the line; nothing is written."""

from pathlib import Path

from ..errors import FapmuscleError


def add_arguments(p):
    p.add_argument("track", metavar="TRACK.fap", help="the MPEG-4 FAP track")
    p.add_argument("--out", required=True, metavar="CAPTURE.csv", help="the CSV to write")


def run(args):
    from ..arkit import tracks

    out = Path(args.out)
    if out.suffix.lower() != ".csv":
        raise FapmuscleError(f"--out {out}: the capture is written as a .csv file")
    track = tracks.read_track(args.track)
    if track.frames < 1:
        raise FapmuscleError(f"{args.track}: the track has no frames")
    text, notes = tracks.track_to_csv(track)
    tracks.write_atomic(out, text)
    print(f"wrote {track.frames} frames at {track.fps:g} fps -> {out}")
    for note in notes:
        print(f"note: {note}")
    return 0
