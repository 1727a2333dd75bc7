"""The phoneme table: every viseme reachable, phones the recogniser knows, fallbacks reported."""
import re
from pathlib import Path

import pytest

from fapmuscle.speech import phonemes

ROOT = Path(__file__).resolve().parents[2]
MDEF = Path("/usr/share/pocketsphinx/model/en-us/en-us/mdef")


def test_every_viseme_has_phonemes():
    assert {p.viseme for p in phonemes.TABLE.values()} == set(range(15))
    assert phonemes.TABLE[phonemes.SILENCE].viseme == 0
    for symbol, viseme in (("p", 1), ("b", 1), ("m", 1), ("f", 2), ("ð", 3), ("t", 4),
                           ("k", 5), ("ʃ", 6), ("s", 7), ("n", 8), ("ɹ", 9), ("a", 10),
                           ("ɛ", 11), ("i", 12), ("ɒ", 13), ("u", 14)):
        assert phonemes.TABLE[symbol].viseme == viseme, symbol


def test_rounded_vowels_round():
    assert all(phonemes.TABLE[s].rounded for s in ("u", "ʊ", "w", "o", "əʊ", "ʃ"))
    assert not any(phonemes.TABLE[s].rounded for s in ("i", "a", "ə", "p", "s"))


def test_arpabet_phones_are_the_models():
    text = MDEF.read_bytes()
    names = set(re.findall(rb"[A-Z+]{1,5}", text[text.index(b"+NSN+"):][:400]))
    known = {n.decode() for n in names}
    for symbol, entry in phonemes.TABLE.items():
        for phone in entry.arpabet.split():
            assert phone in known, (symbol, phone)


def test_nearest_names_table_entries_only():
    assert set(phonemes.NEAREST.values()) <= set(phonemes.TABLE)
    assert not set(phonemes.NEAREST) & set(phonemes.TABLE)


def test_lookup_marks_are_exact_unknowns_fall_back():
    assert phonemes.lookup("iː") == (phonemes.TABLE["i"], True)
    assert phonemes.lookup("ˈɑː") == (phonemes.TABLE["ɑ"], True)
    assert phonemes.lookup("ã") == (phonemes.TABLE["a"], True)  # nasal vowel: the same lips
    assert phonemes.lookup("ø") == (phonemes.TABLE["o"], False)
    assert phonemes.lookup("yː") == (phonemes.TABLE["u"], False)
    assert phonemes.lookup("ɔø") == (phonemes.TABLE["ɔ"], False)
    assert phonemes.lookup("§") == (phonemes.TABLE["ə"], False)


def test_docs_list_the_table():
    doc = (ROOT / "docs" / "speech.md").read_text()
    rows = dict(re.findall(r"^\| (\d+) \| [^|]+ \| ([^|]+) \|", doc, re.M))
    for symbol, entry in phonemes.TABLE.items():
        if symbol != phonemes.SILENCE:
            assert f"`{symbol}`" in rows[str(entry.viseme)].split(), (symbol, entry.viseme)


def test_other_languages_fall_back_by_lip_shape():
    for symbol, nearest in (("ç", "j"), ("çː", "j"), ("tɕ", "tʃ"), ("ʲ", "j"), ("œ̃", "ɔ"),
                            ("ʁ", "ɡ"), ("dʲ", "d")):
        assert phonemes.lookup(symbol) == (phonemes.TABLE[nearest], False), symbol
    assert phonemes.lookup("ə-") == (phonemes.TABLE["ə"], True)  # espeak's syllable mark


VOICES = {
    "de": "Über Bäume fliegen Vögel, ich möchte zwölf Brötchen.",
    "fr": "Un bon vin blanc, deux œufs et une jeune fille heureuse.",
    "es": "El niño lleva una guitarra y cierra la puerta de la calle.",
}


@pytest.mark.parametrize("voice", sorted(VOICES))
def test_other_voices_report_their_fallbacks_and_drop_nothing(tmp_path, voice):
    import json

    from fapmuscle.speech import espeak, say
    from speech_support import run

    r = run("say", VOICES[voice], "--voice", voice, "--out", tmp_path / "t.fap",
            "--json", tmp_path / "t.json")
    assert r.returncode == 0 and "phonemes outside the table" in r.stderr, r.stderr
    report = json.loads((tmp_path / "t.json").read_text())
    fallbacks = {p["symbol"] for p in report["phonemes"] if not phonemes.lookup(p["symbol"])[1]}
    assert fallbacks and fallbacks <= {u["symbol"] for u in report["unknown_phonemes"]}
    # Every phoneme espeak-ng sends is a segment or merged into one.
    spoken = say.speak(VOICES[voice], voice)
    kept = [s for seg in spoken.segments.items for s in (seg.symbol,) + seg.merged if seg.viseme]
    sent = [e.symbol for e in espeak.synthesize(VOICES[voice], voice).events
            if phonemes.lookup(e.symbol)[0].viseme]
    assert kept == sent
