"""arkit2fap and fap2arkit: the 52 weights through the ARKit table to FAPs and back, round trips
both ways on generated tracks, and bad input refused with a message and nothing written."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

from fapmuscle.arkit import capture, convert, table

BIN = Path(__file__).resolve().parents[2] / "bin" / "fapmuscle"
FPS = 60  # Live Link Face's rate; the timecodes count 30 frames a second with .500 halves
FRAMES = 240
ROUND_TRIP_MAE = 0.05  # the bound (measured 0.010 over seeds 0-2, ~12 shapes at once)
SEEDS = (0, 1, 2)
BUMPS = (0, 3)  # each shape rises and falls 0-2 times in a track, as in a capture
BUMP_FRAMES = (5, 30)  # sigma of a rise, in frames
BUMP_HEIGHT = (0.2, 1.0)
AU = 1e-5  # radians in the FAPs' angle unit
SINGLE_TOL = 0.05  # one shape alone: the ridge leaks a little into its neighbours (0.029 at most)


def generated_weights(seed):
    """(FRAMES, 52) weights: each shape a few smooth rises of random height, clamped to 0..1."""
    rng = np.random.default_rng(seed)
    t = np.arange(FRAMES)
    w = np.zeros((FRAMES, len(table.NAMES)))
    for j in range(len(table.NAMES)):
        for _ in range(rng.integers(*BUMPS)):
            centre, sigma = rng.uniform(0, FRAMES), rng.uniform(*BUMP_FRAMES)
            w[:, j] += rng.uniform(*BUMP_HEIGHT) * np.exp(-0.5 * ((t - centre) / sigma) ** 2)
    return np.clip(w, 0.0, 1.0)


def write_capture(path, weights, cell=None, rotations=None):
    """A Live Link Face CSV of `weights`; cell=(row, shape, text) puts text in one cell;
    rotations (F, 9) radians in capture.ROTATIONS order adds those columns."""
    shapes = [capture.COLUMN_OF_SHAPE[n] for n in table.NAMES]
    extra = list(capture.ROTATIONS) if rotations is not None else []
    lines = [",".join([capture.TIMECODE, capture.COUNT, *shapes, *extra])]
    for i, row in enumerate(weights):
        s, f = divmod(i, FPS)
        cells = [f"00:00:{s:02d}:{f // 2:02d}.{500 * (f % 2):03d}", "52",
                 *(f"{w:.6f}" for w in row)]
        if rotations is not None:
            cells += [f"{r:.6f}" for r in rotations[i]]
        if cell and cell[0] == i:
            cells[2 + table.NAMES.index(cell[1])] = cell[2]
        lines.append(",".join(cells))
    path.write_text("\n".join(lines) + "\n")
    return path


def fapmuscle(*args):
    return subprocess.run([str(BIN), *map(str, args)], capture_output=True, text=True,
                          timeout=300)


def test_a_shape_gives_its_table_values_and_sums_clamp_to_the_ranges():
    j = table.NAMES.index("jawOpen")
    w = np.zeros(52)
    w[j] = 0.5
    np.testing.assert_allclose(convert.weights_to_faps(w)[0], table.fap_vector("jawOpen", 0.5))
    stretch = 5  # stretch_l_cornerlip: the shapes that widen the mouth add up past 600 MW
    wide = convert.BASIS[stretch] > 0
    assert convert.BASIS[stretch, wide].sum() > convert.RANGE_HI[stretch]
    every = convert.weights_to_faps(wide.astype(float))[0]
    assert (every >= convert.RANGE_LO).all() and (every <= convert.RANGE_HI).all()
    assert every[stretch] == convert.RANGE_HI[stretch]


def test_each_shape_alone_is_recovered_and_an_antagonist_stays_at_zero():
    for name in table.NAMES:
        w = np.zeros(52)
        w[table.NAMES.index(name)] = 0.6
        back, residual = convert.faps_to_weights(convert.weights_to_faps(w))
        assert np.abs(back[0] - w).max() < SINGLE_TOL, name
        assert residual[0] < 1e-3, name
    w = np.zeros(52)
    w[table.NAMES.index("mouthLeft")] = 0.7  # mouthRight is its exact opposite
    back, _ = convert.faps_to_weights(convert.weights_to_faps(w))
    assert back[0, table.NAMES.index("mouthRight")] < 0.01


@pytest.fixture(scope="module")
def round_trips(tmp_path_factory):
    """[(generated weights, weights after arkit2fap then fap2arkit, folder)] per seed."""
    out = []
    for seed in SEEDS:
        d = tmp_path_factory.mktemp(f"arkit_rt{seed}")
        w = generated_weights(seed)
        run = fapmuscle("arkit2fap", write_capture(d / "in.csv", w), "--out", d / "t.fap")
        assert run.returncode == 0, run.stderr
        run = fapmuscle("fap2arkit", d / "t.fap", "--out", d / "back.csv")
        assert run.returncode == 0, run.stderr
        out.append((w, capture.read(d / "back.csv").weights, d))
    return out


def test_arkit_to_fap_to_arkit_reproduces_the_weights(round_trips):
    mae = [float(np.abs(back - w).mean()) for w, back, _ in round_trips]
    print(f"round trip arkit2fap -> fap2arkit: MAE {np.mean(mae):.4f} "
          f"(per seed {', '.join(f'{m:.4f}' for m in mae)})")
    assert max(mae) < ROUND_TRIP_MAE
    for w, back, _ in round_trips:
        assert back.shape == w.shape


def test_fap_to_arkit_to_fap_reproduces_the_track(round_trips, core):
    _, _, d = round_trips[0]
    run = fapmuscle("arkit2fap", d / "back.csv", "--out", d / "again.fap", "--fps", FPS)
    assert run.returncode == 0, run.stderr
    first, again = core.decode_fap(str(d / "t.fap")), core.decode_fap(str(d / "again.fap"))
    assert again.frames == first.frames and again.fps == first.fps
    rows = convert.SHAPE_FAPS - 1
    scale = np.abs(convert.BASIS[rows]).max(axis=1)  # each FAP's largest shape value
    err = np.abs(again.values[:, rows] - first.values[:, rows]) / scale
    assert err.mean() < 0.01 and err.max() < 0.1, (err.mean(), err.max())


def test_the_csv_is_live_link_faces_layout(round_trips):
    _, _, d = round_trips[0]
    lines = (d / "back.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header[:2] == [capture.TIMECODE, capture.COUNT]
    assert header[2:54] == [capture.COLUMN_OF_SHAPE[n] for n in table.NAMES]
    assert tuple(header[54:]) == capture.ROTATIONS
    assert lines[1].split(",")[:2] == ["00:00:00:00.000", "61"]
    assert lines[2].startswith("00:00:00:01.000,")  # 60 fps timecodes count 60 frames
    back = capture.read(d / "back.csv")
    assert back.fps == FPS and back.frames == FRAMES


def test_head_and_eye_rotation_go_to_their_faps_and_back(tmp_path, core):
    w = generated_weights(1)
    t = np.arange(FRAMES) / FPS
    rot = np.stack([0.3 * np.sin(t * (k + 1)) for k in range(len(capture.ROTATIONS))], axis=1)
    rot[:, [5, 8]] = 0  # eye roll: no FAP carries it
    src = write_capture(tmp_path / "in.csv", w, rotations=rot)
    assert fapmuscle("arkit2fap", src, "--out", tmp_path / "t.fap").returncode == 0
    track = core.decode_fap(str(tmp_path / "t.fap"))
    col = {c: i for i, c in enumerate(capture.ROTATIONS)}
    for column, fap in (("HeadYaw", 49), ("HeadPitch", 48), ("HeadRoll", 50),
                        ("LeftEyeYaw", 23), ("RightEyePitch", 26)):
        np.testing.assert_allclose(track.values[:, fap - 1], rot[:, col[column]] / AU, atol=1,
                                   err_msg=column)  # the eyes from rotation, not eyeLook*
    assert fapmuscle("fap2arkit", tmp_path / "t.fap", "--out", tmp_path / "back.csv"
                     ).returncode == 0
    back = capture.read(tmp_path / "back.csv")
    for column in capture.ROTATIONS:
        np.testing.assert_allclose(back.rotations[column], rot[:, col[column]], atol=2 * AU,
                                   err_msg=column)  # whole AU in the track


def test_the_output_rate_is_resampled(tmp_path, core):
    src = write_capture(tmp_path / "in.csv", generated_weights(0))
    run = fapmuscle("arkit2fap", src, "--out", tmp_path / "t.fap", "--fps", 25)
    assert run.returncode == 0, run.stderr
    track = core.decode_fap(str(tmp_path / "t.fap"))
    assert track.fps == 25 and track.frames == int((FRAMES - 1) / FPS * 25) + 1


def refused(run, out, *phrases):
    assert run.returncode == 2, (run.returncode, run.stderr)
    assert "Traceback" not in run.stderr, run.stderr
    for phrase in phrases:
        assert phrase in run.stderr, run.stderr
    assert out.read_text() == "kept\n"  # an earlier file stays as it was
    assert not list(out.parent.glob("*.tmp"))


def test_a_bad_capture_is_refused_naming_file_line_and_column(tmp_path):
    out = tmp_path / "t.fap"
    out.write_text("kept\n")
    w = generated_weights(0)
    bad = write_capture(tmp_path / "bad.csv", w, cell=(20, "jawOpen", "oops"))
    col = 3 + table.NAMES.index("jawOpen")
    refused(fapmuscle("arkit2fap", bad, "--out", out), out, str(bad),
            f"line 22, column {col} (JawOpen): 'oops' is not a number")
    nan = write_capture(tmp_path / "nan.csv", w, cell=(3, "eyeBlinkLeft", "nan"))
    refused(fapmuscle("arkit2fap", nan, "--out", out), out, "line 5, column 3", "not a finite")
    short = tmp_path / "short.csv"
    short.write_text("Timecode,EyeBlinkLeft\n00:00:00:00.000,0.5\n")
    refused(fapmuscle("arkit2fap", short, "--out", out), out, "line 1", "missing columns")
    refused(fapmuscle("arkit2fap", tmp_path / "absent.csv", "--out", out), out, "absent.csv")


def test_a_bad_track_is_refused_naming_file_and_line(tmp_path):
    out = tmp_path / "c.csv"
    out.write_text("kept\n")
    bad = tmp_path / "bad.fap"
    bad.write_text("2.1 bad 25 1\n" + " ".join(["1"] * 67) + "\n0 " + "0 " * 67 + "\n")
    refused(fapmuscle("fap2arkit", bad, "--out", out), out, "bad.fap:2:", "mask has 67 tokens")


def test_bad_arguments_and_unwritable_outputs_exit_2(tmp_path):
    src = write_capture(tmp_path / "in.csv", generated_weights(0)[:10])
    run = fapmuscle("arkit2fap", src, "--out", tmp_path / "t.txt")
    assert run.returncode == 2 and "written as a .fap file" in run.stderr
    run = fapmuscle("arkit2fap", src, "--out", tmp_path / "t.fap", "--fps", 0)
    assert run.returncode == 2 and "must be positive" in run.stderr
    run = fapmuscle("arkit2fap", src, "--out", tmp_path / "nowhere" / "t.fap")
    assert run.returncode == 2 and "cannot be written" in run.stderr
    assert "Traceback" not in run.stderr
