"""Convert a Live Link Face / Face Cap CSV recording to an MPEG-4 FAP track.

bin/fapmuscle arkit2fap CAPTURE.csv --out TRACK.fap [--fps FPS] [--timecode-fps RATE]

Each frame's 52 ARKit weights become FAP values through the ARKit table (docs/arkit.md): the
weighted sum of the shapes' FAP values, clamped to the FAP ranges. Head rotation goes to FAPs
48-50; eye rotation, when the capture has it, to the eyeball FAPs (else the eyeLook* weights
turn the eyes); measured angles are not clamped. The track is resampled to FPS (default: the capture's rate) and written with
integer values. A bad capture is refused whole, naming the line and column; nothing is written."""

from pathlib import Path

from ..errors import FapmuscleError


def add_arguments(p):
    p.add_argument("capture", metavar="CAPTURE.csv", help="Live Link Face / Face Cap CSV")
    p.add_argument("--out", required=True, metavar="TRACK.fap", help="the track to write")
    p.add_argument("--fps", type=float, help="frame rate of the track (default: the capture's)")
    p.add_argument("--timecode-fps", type=float, metavar="RATE",
                   help="the rate the timecodes count frames in (default: inferred)")


def run(args):
    from ..arkit import capture, tracks
    from ..core import _core

    out = Path(args.out)
    if out.suffix.lower() != ".fap":
        raise FapmuscleError(f"--out {out}: the track is written as a .fap file")
    for flag, rate in (("--fps", args.fps), ("--timecode-fps", args.timecode_fps)):
        if rate is not None and not rate > 0:
            raise FapmuscleError(f"{flag} {rate:g}: a frame rate must be positive")
    cap = capture.read(args.capture, args.timecode_fps)
    track = tracks.capture_to_track(cap, args.fps, name=out.name)
    tracks.write_atomic(out, _core.encode_fap(track))
    eyes = "eye rotation" if any(c in cap.rotations for c in capture.LEFT_EYE + capture.RIGHT_EYE) \
        else "eyeLook* weights"
    print(f"wrote {track.frames} frames at {track.fps:g} fps from {cap.frames} captured rows at "
          f"{cap.fps:g} fps (eyeballs from the {eyes}) -> {out}")
    for note in cap.notes:
        print(f"note: {note}")
    return 0
