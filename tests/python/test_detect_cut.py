"""cut_mouth: joined lips opened along the detected lip line (MediaPipe's canonical face)."""

import numpy as np
import pytest

from fapmuscle.detect import cut_mouth, detect_feature_points
from fapmuscle.detect.mesh import boundary_loops
from fapmuscle.errors import FapmuscleError
from test_detect_support import errors, mediapipe, sample_heads  # noqa: F401


@pytest.fixture(scope="module")
def cut(shared_data):
    V, F, truth = mediapipe(shared_data)
    det = detect_feature_points(V, F)
    return V, F, truth, det, cut_mouth(V, F, det)


def test_cut_opens_a_mouth_loop(cut):
    V, F, _, det, (V2, F2, info) = cut
    line = info["line"]
    assert not info["already_open"]
    assert line[0] == det["points"]["2.5"]["vertex"] and line[-1] == det["points"]["2.4"]["vertex"]
    assert len(V2) == len(V) + len(line) - 2 and len(F2) == len(F)
    assert np.array_equal(V2[: len(V)], V)
    for v, c in info["copies"].items():
        assert np.array_equal(V2[c], V[v])
    loops = [set(lp) for lp in boundary_loops(F2)]
    mouth = [lp for lp in loops if line[0] in lp and line[-1] in lp]
    assert len(mouth) == 1 and len(mouth[0]) == 2 * len(line) - 2
    # the lower lip's polygons took the copies, the upper lip's kept the originals
    lower = info["lower_polygons"]
    assert lower and all(any(x in info["copies"].values() for x in F2[i]) for i in lower)
    zc = np.mean([V[v, 2] for v in line])
    assert np.mean([V[F[i]].mean(0)[2] for i in lower]) < zc


def test_detection_after_the_cut(cut):
    V, _, truth, _, (V2, F2, _) = cut
    r = detect_feature_points(V2, F2)
    assert not any("joined" in w for w in r["warnings"])
    assert r["points"]["2.2"]["vertex"] != r["points"]["2.3"]["vertex"]
    assert r["points"]["2.2"]["confidence"] > 0.6
    err = errors(r, truth, np.ptp(V[:, 0]))
    assert max(err.values()) < 5.0, err


def test_open_mouth_is_left_alone(sample_heads):
    h = sample_heads[(5000, "default")]
    V, F = h.skin_vertices, h.skin_polygons
    det = detect_feature_points(V, F)
    V2, F2, info = cut_mouth(V, F, det)
    assert info["already_open"] and len(V2) == len(V) and F2 == [list(p) for p in F]


def test_cut_needs_the_corners(cut):
    V, F, _, det, _ = cut
    pts = dict(det["points"])
    del pts["2.4"]
    with pytest.raises(FapmuscleError, match="2.4 and 2.5"):
        cut_mouth(V, F, pts)
