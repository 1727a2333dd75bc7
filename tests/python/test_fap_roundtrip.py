import numpy as np
import pytest

from fap_helpers import mask_line, shared_fap_files


def test_decode_encode_roundtrip_every_shared_file(core, shared_data):
    files = shared_fap_files(shared_data)
    assert any(" " in p.name for p in files), "the set includes names with spaces"
    for path in files:
        t = core.decode_fap(str(path))
        back = core.decode_fap_text(core.encode_fap(t))
        assert back == t, path


def test_encoder_writes_68_token_masks_and_integers(core, shared_data):
    t = core.decode_fap(str(shared_data / "fap" / "greta" / "history" / "AU Interpolation_2.fap"))
    text = core.encode_fap(t)
    lines = text.splitlines()
    assert lines[0] == "2.1 AU Interpolation_2.fap 25 1"
    assert len(lines[1].split()) == 68
    assert "." not in lines[2]


def test_write_fap_file(core, tmp_path):
    t = core.decode_fap_text(f"2.1 x 25 1\n{mask_line([3, 4])}\n0 1.5 -2\n")
    p = tmp_path / "out track.fap"
    core.write_fap(t, str(p))
    assert core.decode_fap(str(p)) == t
    assert p.read_text().splitlines()[2] == "0 1.5 -2"
    with pytest.raises(OSError):
        core.write_fap(t, str(tmp_path / "no" / "dir.fap"))


def test_built_track_roundtrip(core):
    rng = np.random.default_rng(1)
    values = np.round(rng.normal(0, 100, (5, 68)), 3)
    values[:, :2] = 0
    vis = np.array([[1, 2, 30]] * 5, float)
    t = core.FapTrack(30, values, viseme=vis, name="built")
    back = core.decode_fap_text(core.encode_fap(t), fill_pairs=False)
    assert back == t
    assert np.array_equal(back.values, values)
