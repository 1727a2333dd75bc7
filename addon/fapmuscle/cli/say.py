"""Speak a line of text: a viseme track (FAP 1) and its speech, via espeak-ng.

bin/fapmuscle say "TEXT" --out TRACK.fap [--wav SPEECH.wav] [--voice en] [--rate WPM]
                  [--fps 25] [--json REPORT]

Phoneme times come from the synthesiser's own events; frame k of the track is at k/fps seconds of
the WAV. The report (JSON) has phonemes (symbol, start, end, viseme), frames, fps, duration, wav
and unknown_phonemes (symbols outside the table, with the viseme they fell back to).
"""

import sys

from . import speech_output


def add_arguments(p):
    from ..speech.espeak import RATE_DEFAULT

    p.add_argument("text", help="what to say")
    p.add_argument("--out", required=True, help="the .fap track to write")
    p.add_argument("--wav", help="also write the speech as a 16-bit WAV")
    p.add_argument("--voice", default="en", help="an espeak-ng voice (default en)")
    p.add_argument("--rate", type=int, default=RATE_DEFAULT, help="words per minute (80..450)")
    speech_output.add_common(p)


def run(args):
    from ..core import _core
    from ..speech import say

    speech_output.check_fps(args.fps)
    spoken = say.speak(args.text, args.voice, args.rate)
    track = say.track(_core, spoken, args.fps)
    audio = (spoken.utterance.samples, spoken.utterance.rate) if args.wav else None
    speech_output.write(_core, track, spoken.segments, spoken.duration, args, audio=audio)
    if spoken.segments.unknown:
        print(f"say: phonemes outside the table: {speech_output.unknown_text(spoken.segments)}",
              file=sys.stderr)
    return 0
