"""The skin solve's Anderson acceleration on the sample head: on the bench's cold expression frames
it stops in fewer global steps than the plain iteration, as close to the converged answer."""

import numpy as np
import pytest

from fapmuscle.cli import benchmark
from rig_support import head

N = 5000  # the plain iteration needs 10 steps here (its cap), as at 100k vertices


@pytest.fixture(scope="module")
def h():
    return head(N)


def rig_with(core, h, **settings):
    s = core.RigSettings()
    for key, value in settings.items():
        setattr(s, key, value)
    return core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                        parts=h.parts, settings=s)


def cold(core, rig, viseme, expression):
    neutral = np.zeros(core.NUM_FAPS)
    rig.evaluate(neutral)
    skin = rig.evaluate(neutral, viseme, expression, copy=True)["skin"]
    report = rig.last_report
    assert report["anderson_rejected"] <= report["iterations"]
    return skin, report["iterations"]


def test_the_window_is_a_setting(core):
    s = core.RigSettings()
    assert 3 <= s.anderson_window <= 5
    s.anderson_window = 0
    assert core.RigSettings.from_dict(s.to_dict()).anderson_window == 0
    with pytest.raises(ValueError, match="anderson_window"):
        core.RigSettings.from_dict({"anderson_window": -1})


@pytest.mark.parametrize("frame", ["joy_viseme_10", "surprise"])
def test_fewer_iterations_to_the_same_answer(core, h, frame):
    viseme, expression = benchmark.expression_frames(core)[frame]
    converged, steps = cold(core, rig_with(core, h, max_iterations=3000, tolerance=1e-10), viseme,
                            expression)
    assert steps < 3000
    plain, plain_steps = cold(core, rig_with(core, h, anderson_window=0), viseme, expression)
    fast, fast_steps = cold(core, rig_with(core, h), viseme, expression)
    assert fast_steps <= 0.6 * plain_steps, (fast_steps, plain_steps)
    # Both stop on the same rule (a step under tolerance x the diagonal), as far from the converged
    # skin as each other: within that tolerance.
    diagonal = np.linalg.norm(np.ptp(h.skin_vertices, axis=0))
    tolerance = core.RigSettings().tolerance
    error = {k: np.linalg.norm(x - converged, axis=1).max() / diagonal
             for k, x in (("plain", plain), ("fast", fast))}
    assert error["plain"] < 0.01
    assert error["fast"] <= error["plain"] + tolerance, error
