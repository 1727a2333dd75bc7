"""The Live Link Face / Face Cap CSV reader and its timeline: good files, columns by name, and
bad input named by line and column."""

import numpy as np
import pytest

from fapmuscle.arkit import capture, timeline
from fapmuscle.arkit.table import NAMES

SHAPE_COLUMNS = [capture.COLUMN_OF_SHAPE[n] for n in NAMES]
HEADER = [capture.TIMECODE, capture.COUNT, *SHAPE_COLUMNS, *capture.ROTATIONS]
JAW = SHAPE_COLUMNS.index("JawOpen")
FRAMES = 90  # 1.5 s at 60 fps, timecodes at 30 fps with half-frame fractions


def timecode(i):
    """Row i of a 60 fps recording whose timecodes count 30 frames a second."""
    s, half = divmod(i, 60)
    return f"10:20:{s + 30:02d}:{half // 2:02d}.{500 * (half % 2):03d}"


def rows(n=FRAMES):
    """Cells per row: jaw opens linearly 0 -> 1, head yaws 0.01 rad per row."""
    out = []
    for i in range(n):
        shapes = ["0"] * 52
        shapes[JAW] = f"{i / (n - 1):.6f}"
        rot = [f"{0.01 * i:.4f}", "0.05", "0", "0.1", "-0.2", "0", "0.1", "-0.2", "0"]
        out.append([timecode(i), "61", *shapes, *rot])
    return out


def csv(header=HEADER, body=None, sep=",", newline="\n"):
    body = rows() if body is None else body
    return newline.join(sep.join(r) for r in [header] + body) + newline


def parse(text, **kw):
    return capture.parse(text, source="rec.csv", **kw)


def test_a_good_file():
    c = parse(csv())
    assert c.frames == FRAMES and c.timecode_fps == 30 and c.fps == 60
    np.testing.assert_allclose(c.times, np.arange(FRAMES) / 60)
    np.testing.assert_allclose(c.weights[:, NAMES.index("jawOpen")], np.linspace(0, 1, FRAMES),
                               atol=1e-6)
    assert c.weights[:, NAMES.index("eyeBlinkLeft")].max() == 0
    np.testing.assert_allclose(c.rotations["HeadYaw"], 0.01 * np.arange(FRAMES))
    assert c.notes == []


def test_columns_in_another_order_and_case_are_matched_by_name():
    order = np.random.default_rng(1).permutation(len(HEADER))
    header = [HEADER[i].lower() if i % 2 else HEADER[i] for i in order]
    body = [[r[i] for i in order] for r in rows()]
    a, b = parse(csv()), parse(csv(header, body))
    np.testing.assert_array_equal(a.weights, b.weights)
    np.testing.assert_array_equal(a.rotations["LeftEyePitch"], b.rotations["LeftEyePitch"])


def test_bom_crlf_and_semicolons_with_comma_decimals():
    text = "\ufeff" + csv(sep=";", newline="\r\n").replace("0.", "0,")
    c = parse(text)
    np.testing.assert_allclose(c.weights, parse(csv()).weights)


def test_rotation_columns_are_optional():
    n = 2 + 52
    c = parse(csv(HEADER[:n], [r[:n] for r in rows()]))
    assert c.rotations == {} and c.frames == FRAMES


def test_a_missing_shape_column_is_named():
    drop = 2 + JAW
    body = [r[:drop] + r[drop + 1:] for r in rows()]
    with pytest.raises(capture.CaptureError, match=r"rec.csv: line 1: missing column JawOpen$"):
        parse(csv(HEADER[:drop] + HEADER[drop + 1:], body))


def test_an_extra_column_is_named_with_its_place():
    body = [r + ["1"] for r in rows()]
    with pytest.raises(capture.CaptureError, match=r"line 1, column 64: unknown column 'Mood'"):
        parse(csv(HEADER + ["Mood"], body))


def test_a_row_with_too_few_cells():
    body = rows()
    body[4] = body[4][:-1]
    with pytest.raises(capture.CaptureError, match=r"line 6: 62 cells, the header has 63"):
        parse(csv(body=body))


def test_a_bad_timecode_names_line_and_column():
    body = rows()
    body[2][0] = "10:20:30:1x"
    with pytest.raises(capture.CaptureError,
                       match=r"line 4, column 1 \(Timecode\): timecode '10:20:30:1x' is not"):
        parse(csv(body=body))


def test_a_timecode_going_backwards():
    body = rows()
    body[7][0], body[8][0] = body[8][0], body[7][0]
    with pytest.raises(capture.CaptureError, match=r"line 10, column 1 \(Timecode\): the "
                                                   r"timecode goes backwards \(line 9\)"):
        parse(csv(body=body))


@pytest.mark.parametrize("cell, why", [("abc", "'abc' is not a number"), ("", "the cell is empty"),
                                       ("nan", "'nan' is not a finite number")])
def test_a_bad_value_names_line_and_column(cell, why):
    body = rows()
    body[10][2 + JAW] = cell
    where = rf"line 12, column {3 + JAW} \(JawOpen\)"
    with pytest.raises(capture.CaptureError, match=rf"{where}: {why}"):
        parse(csv(body=body))


def test_values_outside_0_1_are_clamped_and_reported():
    body = rows()
    body[3][2 + JAW], body[5][2 + JAW] = "1.2", "-0.1"
    c = parse(csv(body=body))
    j = NAMES.index("jawOpen")
    assert c.weights[3, j] == 1 and c.weights[5, j] == 0
    assert c.notes == ["JawOpen: 2 values outside 0..1 clamped (first on line 5)"]


def test_a_given_timecode_rate():
    c = parse(csv(), timecode_fps=60)  # the same frame fields read as 60ths of a second
    assert c.timecode_fps == 60 and c.fps == 120
    with pytest.raises(capture.CaptureError, match="frame 29.5, past the given rate 24"):
        parse(csv(), timecode_fps=24)


def test_lay_out_at_the_capture_rate_and_resampled():
    c = parse(csv())
    keys = timeline.lay_out(c, c.fps, start_frame=10)
    np.testing.assert_allclose(keys.frames, 10 + np.arange(FRAMES))
    np.testing.assert_allclose(keys.faps[49], 0.01 * np.arange(FRAMES) / timeline.AU)
    assert set(keys.faps) == {48, 49, 50, 23, 24, 25, 26}
    res = timeline.lay_out(c, 24, start_frame=1, resample=True)
    assert len(res.frames) == 36  # 89/60 s at 24 fps: frames 0..35
    np.testing.assert_allclose(res.frames, 1 + np.arange(36))
    np.testing.assert_allclose(res.weights[:, NAMES.index("jawOpen")], np.arange(36) / 24 * 60 / 89,
                               atol=1e-6)


def test_smoothing_keeps_a_ramp_and_damps_noise():
    ramp = np.linspace(0, 1, 50)
    np.testing.assert_allclose(timeline.smooth(ramp, 2)[10:-10], ramp[10:-10], atol=1e-9)
    noise = np.random.default_rng(0).normal(size=200)
    assert timeline.smooth(noise, 2).std() < 0.5 * noise.std()
    np.testing.assert_array_equal(timeline.smooth(noise, 0), noise)
