import numpy as np
import pytest


def ramp(core):
    v = np.zeros((3, 68))
    v[:, 2] = [0, 100, 50]
    vis = np.array([[1, 1, 0], [2, 2, 63], [3, 3, 0]], float)
    return core.FapTrack(10, v, viseme=vis)


def test_resample_interpolates_values_and_picks_nearest_selects(core):
    r = ramp(core).resample(20)
    assert r.fps == 20 and r.frames == 5
    assert list(r.values[:, 2]) == [0, 50, 100, 75, 50]
    assert r.viseme[1, 2] == 31.5
    assert list(r.viseme[:, 0]) == [1, 2, 2, 3, 3]
    assert core.resample(ramp(core), 20) == r


def test_resampled_track_survives_write_and_read(core):
    r = ramp(core).resample(7)
    assert core.decode_fap_text(core.encode_fap(r)) == r


def test_resample_rejects_bad_rate(core):
    with pytest.raises(ValueError):
        ramp(core).resample(0)


def test_resample_shared_file_keeps_duration(core, shared_data):
    t = core.decode_fap(str(shared_data / "fap" / "xface" / "joy.fap"))
    r = t.resample(60)
    assert r.frames == int((t.frames - 1) / 25 * 60 + 1e-9) + 1
    assert r.values[0, 2] == t.values[0, 2] and r.values[-1, 2] == t.values[-1, 2]
