"""Forced alignment with pocketsphinx (Debian's python3-pocketsphinx, en-us model): the
transcript's phonemes become one dictionary word each, and a grammar that is exactly their
sequence (the decoder may put silence between them) makes the recogniser time every phoneme.

pocketsphinx works on 16 kHz audio in 10 ms frames; `align_phones` returns the phones' start and
end times and the acoustic score of each, and None when the audio cannot reach the grammar's end.
"""

import os
import tempfile
from typing import List, NamedTuple, Optional

import numpy as np

from ..errors import FapmuscleError

MODEL_DIR = "/usr/share/pocketsphinx/model/en-us/en-us"
PHONE_LM = "/usr/share/pocketsphinx/model/en-us/en-us-phone.lm.bin"
RATE = 16000
FRAME_SECONDS = 0.01
PASSES = 4  # alignments, each delayed a quarter of a frame more (`averaged`)
# A boundary before frame k lies between the centres of frames k-1 and k (25.6 ms windows every
# 10 ms): 7.8 ms after frame k's first sample.
BOUNDARY_OFFSET = 0.0078
PAD_SECONDS = 0.3
DITHER = 10.0  # int16 units, about -70 dB
PAUSE = "SIL"
# No pruning to speak of: the grammar is one path, so pruning saves little, and narrower beams
# (1e-80) lost the only path on a 50-phone sentence.
_BEAM = 1e-300
FREE_BEAMS = {"-beam": 1e-30, "-pbeam": 1e-30, "-wbeam": 1e-30}


class PhoneTime(NamedTuple):
    index: int  # into the phones given
    start: float
    end: float
    score: float  # acoustic log score per frame (pocketsphinx's log base, about 1.0001)


def _decoder_class():
    try:
        from pocketsphinx import Decoder
    except ImportError as exc:
        raise FapmuscleError("align needs pocketsphinx: install the Debian packages "
                             "python3-pocketsphinx and pocketsphinx-en-us") from exc
    if not os.path.isdir(MODEL_DIR):
        raise FapmuscleError(f"the en-us acoustic model is missing ({MODEL_DIR}): install the "
                             "Debian package pocketsphinx-en-us")
    return Decoder


def resample(samples, rate):
    """Mono float samples at `rate` -> int16 at 16 kHz (polyphase, anti-aliased)."""
    from fractions import Fraction

    from scipy.signal import resample_poly

    ratio = Fraction(RATE, rate).limit_denominator(1000)
    out = resample_poly(samples, ratio.numerator, ratio.denominator)
    return np.clip(np.rint(out * 32767), -32768, 32767).astype(np.int16)


def _config(Decoder, tmp, dict_phones):
    dict_path = os.path.join(tmp, "phones.dict")
    with open(dict_path, "w") as f:
        f.writelines(f"{word} {phones}\n" for word, phones in dict_phones)
    config = Decoder.default_config()
    config.set_string("-hmm", MODEL_DIR)
    config.set_string("-dict", dict_path)
    config.set_string("-logfn", os.devnull)
    config.set_string("-cmn", "batch")  # the whole utterance is at hand
    config.set_float("-beam", _BEAM)
    config.set_float("-pbeam", _BEAM)
    config.set_float("-wbeam", _BEAM)
    return config


def _padded(audio16):
    """Leading and trailing silence as the model was trained with, and a faint seeded noise so
    that digital silence (a synthesiser's pauses) has finite log energies."""
    pad = np.zeros(int(PAD_SECONDS * RATE))
    signal = np.concatenate([pad, audio16.astype(np.float64), pad])
    signal += np.random.default_rng(0).normal(0.0, DITHER, len(signal))
    return np.clip(np.rint(signal), -32768, 32767).astype(np.int16)


def _decode(decoder, audio16):
    decoder.start_utt()
    decoder.process_raw(_padded(audio16).tobytes(), False, True)
    decoder.end_utt()


def _time(frame):
    return frame * FRAME_SECONDS + BOUNDARY_OFFSET - PAD_SECONDS


def align_phones(audio16, arpabet) -> Optional[List[PhoneTime]]:
    """Time each ARPAbet phone (or space-separated phones) of `arpabet` in `audio16`; a pause
    (SIL) the recording leaves out gets no entry. None: the audio never reaches the end."""
    Decoder = _decoder_class()
    with tempfile.TemporaryDirectory(prefix="fapmuscle-align-") as tmp:
        decoder = Decoder(_config(Decoder, tmp, [(f"ph{i}", p) for i, p in enumerate(arpabet)]))
        # A pause in the transcript's phonemes may or may not be in the recording.
        grammar = " ".join(f"[ph{i}]" if p == PAUSE else f"ph{i}" for i, p in enumerate(arpabet))
        decoder.set_jsgf_string("transcript",
                                f"#JSGF V1.0;\ngrammar transcript;\npublic <s> = {grammar} ;\n")
        decoder.set_search("transcript")
        _decode(decoder, audio16)
        if decoder.hyp() is None:
            return None
        return [PhoneTime(int(seg.word[2:]), _time(seg.start_frame), _time(seg.end_frame + 1),
                          seg.ascore / (seg.end_frame - seg.start_frame + 1))
                for seg in decoder.seg() if seg.word.startswith("ph")]


def averaged(audio16, arpabet, phones, step=lambda fraction: None):
    """More passes on the audio delayed by a quarter, a half and three quarters of a frame:
    each boundary is the mean over the passes that time the same phones, so the frame grid no
    longer rounds it and the recogniser's choice of frame is heard up to four times.
    `step(fraction)` is told as each pass ends."""
    passes = [phones]
    for k in range(1, PASSES):
        delay = k * FRAME_SECONDS / PASSES
        shifted = align_phones(np.concatenate([np.zeros(int(round(delay * RATE)), np.int16),
                                               audio16]), arpabet)
        if shifted and [p.index for p in shifted] == [p.index for p in phones]:
            passes.append([p._replace(start=p.start - delay, end=p.end - delay)
                           for p in shifted])
        step(k / (PASSES - 1))
    return [p._replace(start=float(np.mean([q[i].start for q in passes])),
                       end=float(np.mean([q[i].end for q in passes])))
            for i, p in enumerate(phones)]


def free_phones(audio16):
    """The best phone sequence with no transcript (phone loop with the model's phone LM):
    [(start, end, acoustic score)], the reference a forced alignment is measured against."""
    Decoder = _decoder_class()
    with tempfile.TemporaryDirectory(prefix="fapmuscle-align-") as tmp:
        config = _config(Decoder, tmp, [])
        config.set_string("-allphone", PHONE_LM)
        config.set_boolean("-allphone_ci", True)
        for beam, value in FREE_BEAMS.items():
            config.set_float(beam, value)
        decoder = Decoder(config)
        _decode(decoder, audio16)
        return [(_time(seg.start_frame), _time(seg.end_frame + 1), seg.ascore)
                for seg in decoder.seg()]
