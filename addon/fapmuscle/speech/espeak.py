"""espeak-ng through its C API (ctypes): synthesised samples plus the synthesiser's own phoneme
events, each with its sample position in the output.

ctypes rather than a C++ binding in `_core`: the library is loaded only when speech is asked for,
so the core (and the whole add-on) still loads on a machine without espeak-ng, and a missing
library is one clear FapmuscleError instead of an ImportError of `_core`.
"""

import ctypes
import threading
from typing import List, NamedTuple

import numpy as np

from ..errors import FapmuscleError

LIBRARY = "libespeak-ng.so.1"

# speak_lib.h (API revision 12)
_AUDIO_OUTPUT_SYNCHRONOUS = 2
_INITIALIZE_PHONEME_EVENTS = 0x0001
_INITIALIZE_PHONEME_IPA = 0x0002
_INITIALIZE_DONT_EXIT = 0x8000
_EVENT_LIST_TERMINATED = 0
_EVENT_PHONEME = 7
_POS_CHARACTER = 1
_CHARS_UTF8 = 1
_PARAM_RATE = 1
_EE_OK = 0
RATE_MIN, RATE_MAX, RATE_DEFAULT = 80, 450, 175  # words per minute


class _EventId(ctypes.Union):
    _fields_ = [("number", ctypes.c_int), ("name", ctypes.c_char_p),
                ("string", ctypes.c_char * 8)]


class _Event(ctypes.Structure):
    _fields_ = [("type", ctypes.c_int), ("unique_identifier", ctypes.c_uint),
                ("text_position", ctypes.c_int), ("length", ctypes.c_int),
                ("audio_position", ctypes.c_int), ("sample", ctypes.c_int),
                ("user_data", ctypes.c_void_p), ("id", _EventId)]


_CALLBACK = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.POINTER(ctypes.c_short), ctypes.c_int,
                             ctypes.POINTER(_Event))


class PhonemeEvent(NamedTuple):
    symbol: str  # IPA; "" is espeak's pause
    sample: int  # first sample of the phoneme in the output


class Utterance(NamedTuple):
    samples: np.ndarray  # int16 mono
    rate: int  # Hz
    events: List[PhonemeEvent]


class _Engine:
    """espeak-ng keeps global state: one engine per process, one synthesis at a time."""

    def __init__(self):
        try:
            self.lib = ctypes.CDLL(LIBRARY)
        except OSError as exc:
            raise FapmuscleError(f"espeak-ng is not installed ({exc}); install the Debian "
                                 "packages libespeak-ng1 and espeak-ng-data") from exc
        options = _INITIALIZE_PHONEME_EVENTS | _INITIALIZE_PHONEME_IPA | _INITIALIZE_DONT_EXIT
        self.rate = self.lib.espeak_Initialize(_AUDIO_OUTPUT_SYNCHRONOUS, 0, None, options)
        if self.rate <= 0:
            raise FapmuscleError("espeak-ng could not start: is espeak-ng-data installed?")
        self.lib.espeak_SetVoiceByName.argtypes = [ctypes.c_char_p]
        self.lib.espeak_Synth.argtypes = [ctypes.c_char_p, ctypes.c_size_t, ctypes.c_uint,
                                          ctypes.c_int, ctypes.c_uint, ctypes.c_uint,
                                          ctypes.c_void_p, ctypes.c_void_p]
        self._chunks, self._events = [], []
        self._callback = _CALLBACK(self._on_audio)  # kept alive as long as the engine
        self.lib.espeak_SetSynthCallback(self._callback)
        self.lock = threading.Lock()

    def _on_audio(self, wav, count, events):
        if wav and count > 0:
            self._chunks.append(np.ctypeslib.as_array(wav, shape=(count,)).copy())
        i = 0
        while events[i].type != _EVENT_LIST_TERMINATED:
            e = events[i]
            if e.type == _EVENT_PHONEME:
                name = bytes(e.id.string).split(b"\0", 1)[0].decode("utf-8", "replace")
                self._events.append(PhonemeEvent(name, e.sample))
            i += 1
        return 0  # 0: go on synthesising

    def synthesize(self, text, voice, rate):
        with self.lock:
            if self.lib.espeak_SetVoiceByName(voice.encode()) != _EE_OK:
                raise FapmuscleError(f"espeak-ng has no voice '{voice}' (see `espeak-ng "
                                     "--voices` for the names)")
            self.lib.espeak_SetParameter(_PARAM_RATE, int(rate), 0)
            self._chunks, self._events = [], []
            data = text.encode("utf-8")
            err = self.lib.espeak_Synth(data, len(data) + 1, 0, _POS_CHARACTER, 0, _CHARS_UTF8,
                                        None, None)
            if err != _EE_OK:
                raise FapmuscleError(f"espeak-ng failed to synthesise the text (error {err})")
            samples = (np.concatenate(self._chunks) if self._chunks
                       else np.zeros(0, dtype=np.int16))
            return Utterance(samples.astype(np.int16), self.rate, list(self._events))


_engine = None


def synthesize(text, voice="en", rate=RATE_DEFAULT):
    """Speak `text` with an espeak-ng voice at `rate` words per minute."""
    global _engine
    if not RATE_MIN <= rate <= RATE_MAX:
        raise FapmuscleError(f"rate {rate} words per minute is outside espeak-ng's "
                             f"{RATE_MIN}..{RATE_MAX}")
    if _engine is None:
        _engine = _Engine()
    return _engine.synthesize(text, voice, rate)
