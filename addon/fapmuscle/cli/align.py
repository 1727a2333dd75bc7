"""Align a recorded line to its transcript: the same viseme track as `say`, timed by
pocketsphinx's forced alignment of the transcript's phonemes (espeak-ng's) to the recording.

bin/fapmuscle align SPEECH.wav "TRANSCRIPT" --out TRACK.fap [--voice en] [--stops release]
                    [--fps 25] [--json REPORT]

Audio that does not hold the transcript (silence, noise, another language, other words) exits
with status 2 and says why; stretches that fail inside an aligned recording are reported
(stderr and the report's alignment.failed) and kept silent in the track. The report has the keys
of `say`'s plus alignment (median_deficit, squeezed, tempo, failed, stops).
"""

import sys

from . import speech_output


def add_arguments(p):
    from ..speech.align import STOPS

    p.add_argument("wav", help="the recording (PCM or float WAV, any rate and channels)")
    p.add_argument("transcript", help="what the recording says")
    p.add_argument("--out", required=True, help="the .fap track to write")
    p.add_argument("--voice", default="en",
                   help="the espeak-ng voice that turns the transcript into phonemes")
    p.add_argument("--stops", choices=STOPS, default=STOPS[0],
                   help="where p t k b d g start: at their release, as say times them "
                        "(default), or at their closure, as recorded speech is labelled")
    speech_output.add_common(p)


def run(args):
    from ..core import _core
    from ..speech import align, timeline

    speech_output.check_fps(args.fps)
    aligned = align.align(args.wav, args.transcript, args.voice, stops=args.stops)
    track = timeline.track_from_segments(_core, aligned.segments, aligned.duration, args.fps,
                                         "speech")
    extra = {"alignment": {**align.verdict_report(aligned.verdict), "stops": args.stops}}
    speech_output.write(_core, track, aligned.segments, aligned.duration, args, extra)
    for s in aligned.verdict.failed:
        print(f"align: {args.wav}: {s.start:.2f}-{s.end:.2f} s failed to align "
              f"(score {s.deficit:.0f}); silent in the track", file=sys.stderr)
    return 0
