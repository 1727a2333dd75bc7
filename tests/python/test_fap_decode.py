import numpy as np
import pytest

from fap_helpers import mask_line, shared_fap_files


def two_frames(tokens=68):
    return (f"2.1 joy.fap 25 2\n{mask_line([3, 19], tokens)}\n0 120 -30\n"
            f"{mask_line([3], tokens)}\n1 240\n")


def test_track_arrays(core):
    t = core.decode_fap_text(two_frames())
    assert (t.version, t.name, t.fps, t.frames) == ("2.1", "joy.fap", 25.0, 2)
    assert t.values.shape == (2, 68) and t.values.dtype == np.float64
    assert t.mask.shape == (2, 68) and t.mask.dtype == np.bool_
    assert t.viseme.shape == (2, 3) and t.expression.shape == (2, 4)
    assert list(t.frame_numbers) == [0, 1]
    assert t.values[0, 2] == 120 and t.values[0, 18] == -30 and t.values[1, 2] == 240
    assert t.values[1, 18] == -30, "untransmitted FAPs keep their last value"
    assert not t.mask[1, 18] and t.mask[1, 2]


def test_69_token_masks_crlf_tabs_comments_no_final_newline(core):
    ref = core.decode_fap_text(two_frames())
    text = ("# a comment\r\n" + two_frames(69).replace("\n", "\r\n").replace(" 120 ", "\t120\t")
            .replace("1 240\r\n", "  # comment\r\n1 240"))
    t = core.decode_fap_text(text)
    assert np.array_equal(t.values, ref.values) and np.array_equal(t.mask, ref.mask)


def test_viseme_expression_forms(core):
    x = core.decode_fap_text(f"2.1 x 25 1\n{mask_line([1, 2, 3])}\n0 3 7 20 1 1 50 6 10 0 1 99\n")
    assert list(x.viseme[0]) == [3, 7, 20] and list(x.expression[0]) == [1, 50, 6, 10]
    assert x.values[0, 2] == 99
    g = core.decode_fap_text(f"2.1 x 25 1\n{mask_line([1, 2, 3], 69)}\n0 5 2 99\n")
    assert list(g.viseme[0]) == [5, 5, 63] and list(g.expression[0]) == [2, 63, 0, 0]


def test_fill_pairs_default_and_mirror_option(core):
    text = f"2.1 x 25 1\n{mask_line([4, 6])}\n0 50 -7\n"
    t = core.decode_fap_text(text)
    assert t.values[0, 50] == 50 and t.values[0, 52] == -7  # FAP 51, 53 from 4, 6
    assert not t.mask[0, 50]
    assert t.values[0, 6] == 0  # no left/right copy by default
    off = core.decode_fap_text(text, fill_pairs=False)
    assert off.values[0, 50] == 0
    m = core.decode_fap_text(text, fill_mirror=True)
    assert m.values[0, 6] == -7 and m.values[0, 53] == -7  # FAP 7 and 54


def test_error_is_value_error_with_file_line_reason(core):
    bad = "2.1 joy.fap 25 1\n" + " ".join(["0"] * 67) + "\n0\n"
    with pytest.raises(core.FapFormatError) as e:
        core.decode_fap_text(bad, "joy.fap")
    assert isinstance(e.value, ValueError)
    assert str(e.value) == "joy.fap:2: mask has 67 tokens, expected 68 or 69"
    assert (e.value.file, e.value.line) == ("joy.fap", 2)
    assert e.value.reason == "mask has 67 tokens, expected 68 or 69"


def test_file_errors(core, tmp_path):
    p = tmp_path / "bad name.fap"
    p.write_text("2.1 x 25 3\n" + mask_line([3]) + "\n0 1\n")
    with pytest.raises(core.FapFormatError, match=r"bad name\.fap:4: file ends after 1 frames"):
        core.decode_fap(str(p))
    assert core.decode_fap(str(p), strict_frames=False).frames == 1
    with pytest.raises(FileNotFoundError):
        core.decode_fap(str(tmp_path / "missing.fap"))


@pytest.mark.parametrize("text,reason", [
    ("", "empty file"),
    ("9.9 x 25 1\n", "unsupported version '9.9'"),
    ("2.1 x 0 1\n", "frame rate '0' is not a positive number"),
    ("2.1 x 25 1\n" + mask_line([3]) + "\n0 nan\n", "'nan' is not a finite number"),
    ("2.1 x 25 1\n" + mask_line([3, 4]) + "\n0 1\n", "value line has 1 values"),
    ("2.1 x 25 1\n" + mask_line([1]) + "\n0 99 0 0 0\n", "viseme_select1 is 99"),
])
def test_bad_input_never_crashes(core, text, reason):
    with pytest.raises(core.FapFormatError, match=reason):
        core.decode_fap_text(text)


def test_every_shared_file_decodes_with_header_frame_count(core, shared_data):
    for path in shared_fap_files(shared_data):
        header = path.read_text().split("\n", 1)[0].split()
        t = core.decode_fap(str(path))
        assert t.frames == int(header[-1]), path
        assert t.version == header[0]
        assert t.values.shape == (t.frames, 68)


def test_xface_joy_known_frame(core, shared_data):
    t = core.decode_fap(str(shared_data / "fap" / "xface" / "joy.fap"))
    assert t.frames == 108
    assert list(t.values[1, 2:7]) == [0, 8, 10, 1, 1]  # "1 0 8 10 1 1 ..."


def test_mutated_files_raise_format_errors_only(core, shared_data):
    """Random byte edits of a real file: every outcome is a track or a FapFormatError."""
    import random

    base = (shared_data / "fap" / "xface" / "joy.fap").read_bytes()
    rng = random.Random(3)
    errors = 0
    for _ in range(300):
        b = bytearray(base)
        for _ in range(rng.randint(1, 4)):
            i = rng.randrange(len(b))
            b[i] = rng.choice(b"0123456789 \t\r\n#-.+e")
        try:
            t = core.decode_fap_text(b.decode("latin-1"), "joy.fap")
            assert core.decode_fap_text(core.encode_fap(t)) == t
        except core.FapFormatError as exc:
            assert str(exc).startswith("joy.fap:")
            errors += 1
    assert errors > 0
