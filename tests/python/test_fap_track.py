import numpy as np
import pytest


def test_constructor_defaults(core):
    v = np.zeros((3, 68))
    v[:, 2] = [0, 10, 20]
    t = core.FapTrack(25, v)
    assert (t.version, t.name, t.fps, t.frames, len(t)) == ("2.1", "track", 25.0, 3, 3)
    assert t.mask[:, 2:].all() and not t.mask[:, :2].any()
    assert list(t.frame_numbers) == [0, 1, 2]
    assert np.array_equal(t.values, v)


def test_arrays_are_views_and_setters_check_shapes(core):
    t = core.FapTrack(25, np.zeros((2, 68)))
    t.values[1, 2] = 7
    assert t.values[1, 2] == 7
    t.values = np.ones((2, 68))
    assert t.values.sum() == 136
    with pytest.raises(ValueError, match=r"values has shape \(3, 68\), expected \(2, 68\)"):
        t.values = np.ones((3, 68))
    with pytest.raises(ValueError):
        t.fps = 0
    with pytest.raises(ValueError):
        t.version = "3.0"


def test_constructor_validates(core):
    with pytest.raises(ValueError, match="shape"):
        core.FapTrack(25, np.zeros((2, 67)))
    with pytest.raises(ValueError, match="viseme"):
        core.FapTrack(25, np.zeros((2, 68)), viseme=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="select1 is 20"):
        core.FapTrack(25, np.zeros((1, 68)), viseme=np.array([[20, 0, 0]]))
    with pytest.raises(ValueError, match="fps"):
        core.FapTrack(-1, np.zeros((1, 68)))


def test_equality_and_copy(core):
    a = core.FapTrack(25, np.zeros((2, 68)))
    b = a.copy()
    assert a == b
    b.values[0, 5] = 1
    assert a != b and a.values[0, 5] == 0
