"""The one phoneme table: IPA phoneme (as espeak-ng names it) -> MPEG-4 viseme, the recogniser's
ARPAbet phone (for forced alignment), and whether the lips round (rounding anticipates).

Visemes (FAP 1): 0 silence, 1 p b m, 2 f v, 3 th dh, 4 t d, 5 k g, 6 ch jh sh zh, 7 s z, 8 n l,
9 r, 10 a, 11 e, 12 i, 13 o, 14 u. Diphthongs take the viseme of their first (stronger) element.
docs/speech.md is written from this table; a symbol not in it falls back to the nearest entry
(`lookup`) and the caller reports it.
"""

import unicodedata
from typing import NamedTuple


class Phoneme(NamedTuple):
    viseme: int
    arpabet: str  # pocketsphinx en-us phone; SIL for pauses
    rounded: bool = False


SILENCE = ""  # espeak-ng names its pause phoneme "_", which reaches the IPA events as ""

TABLE = {
    SILENCE: Phoneme(0, "SIL"),
    # 1 bilabials
    "p": Phoneme(1, "P"), "b": Phoneme(1, "B"), "m": Phoneme(1, "M"),
    # 2 labiodentals
    "f": Phoneme(2, "F"), "v": Phoneme(2, "V"),
    # 3 dentals
    "θ": Phoneme(3, "TH"), "ð": Phoneme(3, "DH"),
    # 4 alveolar stops, flap and glottal stop
    "t": Phoneme(4, "T"), "d": Phoneme(4, "D"), "ɾ": Phoneme(4, "D"), "ʔ": Phoneme(4, "T"),
    # 5 velars and h
    "k": Phoneme(5, "K"), "ɡ": Phoneme(5, "G"), "g": Phoneme(5, "G"), "ŋ": Phoneme(5, "NG"),
    "x": Phoneme(5, "HH"), "h": Phoneme(5, "HH"),
    # 6 postalveolars (the lips protrude)
    "ʃ": Phoneme(6, "SH", True), "ʒ": Phoneme(6, "ZH", True), "tʃ": Phoneme(6, "CH", True),
    "dʒ": Phoneme(6, "JH", True),
    # 7 sibilants
    "s": Phoneme(7, "S"), "z": Phoneme(7, "Z"),
    # 8 alveolar nasal and lateral
    "n": Phoneme(8, "N"), "l": Phoneme(8, "L"), "ɫ": Phoneme(8, "L"),
    # 9 r sounds
    "ɹ": Phoneme(9, "R"), "r": Phoneme(9, "R"), "ɚ": Phoneme(9, "ER"), "ɝ": Phoneme(9, "ER"),
    # 10 open vowels
    "a": Phoneme(10, "AA"), "ɑ": Phoneme(10, "AA"), "æ": Phoneme(10, "AE"), "ɐ": Phoneme(10, "AH"),
    "ʌ": Phoneme(10, "AH"), "aɪ": Phoneme(10, "AY"), "aʊ": Phoneme(10, "AW"),
    "aɪə": Phoneme(10, "AY"), "aʊə": Phoneme(10, "AW"),
    # 11 mid front and central vowels
    "e": Phoneme(11, "EH"), "ɛ": Phoneme(11, "EH"), "eɪ": Phoneme(11, "EY"),
    "eə": Phoneme(11, "EH"), "ɛə": Phoneme(11, "EH"), "ə": Phoneme(11, "AH"),
    "ɜ": Phoneme(11, "ER"), "əl": Phoneme(11, "AH L"),
    # 12 close front vowels and j
    "i": Phoneme(12, "IY"), "ɪ": Phoneme(12, "IH"), "ᵻ": Phoneme(12, "IH"), "j": Phoneme(12, "Y"),
    "iə": Phoneme(12, "IY"), "ɪə": Phoneme(12, "IH"),
    # 13 rounded mid and open-mid back vowels
    "o": Phoneme(13, "OW", True), "ɔ": Phoneme(13, "AO", True), "ɒ": Phoneme(13, "AA", True),
    "oʊ": Phoneme(13, "OW", True), "əʊ": Phoneme(13, "OW", True), "ɔɪ": Phoneme(13, "OY", True),
    # 14 close rounded vowels and w
    "u": Phoneme(14, "UW", True), "ʊ": Phoneme(14, "UH", True), "w": Phoneme(14, "W", True),
    "ʊə": Phoneme(14, "UH", True),
}

# Sounds of other languages (and rare English ones) -> the entry nearest in place of
# articulation and lip shape. Only names TABLE's keys, so visemes stay defined once.
NEAREST = {
    "β": "b", "ɸ": "f", "ʋ": "v", "c": "k", "ɟ": "ɡ", "q": "k", "ɣ": "ɡ", "χ": "x", "ħ": "h",
    "ɦ": "h", "ç": "j", "ɕ": "ʃ", "ʑ": "ʒ", "tɕ": "tʃ", "dʑ": "dʒ", "ʂ": "ʃ", "ʐ": "ʒ",
    "ɲ": "n", "ɳ": "n", "ʎ": "l", "ɭ": "l", "ʀ": "ɡ", "ʁ": "ɡ", "ɻ": "ɹ", "ɽ": "ɾ", "ts": "s",
    "dz": "z", "ʲ": "j", "y": "u", "ʏ": "ʊ", "ø": "o", "œ": "ɔ", "ɶ": "a", "ɯ": "u", "ɤ": "o",
    "ɨ": "ᵻ", "ʉ": "u", "ɵ": "o", "ɘ": "ə", "ä": "a",
}

# Marks that change length, stress, syllables or voice quality but not the lips.
_MARKS = "ːˑˈˌ'-\u02de"


def _unmarked(symbol):
    return "".join(ch for ch in symbol if ch not in _MARKS)


def _bare(symbol):
    """Also without combining diacritics (nasal, syllabic, ...); `ç` loses its cedilla here, so
    the forms with them are tried first."""
    decomposed = unicodedata.normalize("NFD", _unmarked(symbol))
    return unicodedata.normalize("NFC", "".join(ch for ch in decomposed
                                                if not unicodedata.combining(ch)))


def lookup(symbol):
    """(Phoneme, exact): exact is False when the symbol fell back to a nearest entry."""
    if symbol in TABLE:
        return TABLE[symbol], True
    forms = [f for f in dict.fromkeys((_unmarked(symbol), _bare(symbol))) if f]
    for form in forms:
        if form in TABLE:
            return TABLE[form], True
    # Longest known start: "aɪə" -> "aɪ", "dʲ" -> "d", "ɔø" -> "ɔ".
    for form in forms:
        for end in range(len(form), 0, -1):
            head = form[:end]
            if head in TABLE:
                return TABLE[head], False
            if head in NEAREST:
                return TABLE[NEAREST[head]], False
    return TABLE["ə"], False  # nothing recognisable: a neutral, half-open mouth
