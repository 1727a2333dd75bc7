"""The exact bake's streaming basis on a rig's solved frames: it matches the in-memory basis on
short takes, holds the bound on every frame, and its memory stays flat as the take grows."""

import json
import subprocess
import sys

import numpy as np
import pytest

from fapmuscle.core import _core
from fapmuscle.samplehead.take import take_track
from rig_support import head, rig_for

BOUND = 2e-4  # of the head diagonal: the bake's default tolerance
# On one chunk the residuals' directions, taken largest first, need at most this many times the
# in-memory SVD's shapes (37 and 38-39 on the 2,500-vertex sample head).
SHORT_TAKE_EXTRA = 1.1


def solved_take(frames, vertices=2500):
    h = head(vertices)
    rig = rig_for((vertices, None))
    rig.evaluate(np.zeros(68))
    skin = rig.evaluate_track(take_track(frames))
    neutral = np.asarray(h.skin_vertices)
    diag = float(np.linalg.norm(np.ptp(neutral, axis=0)))
    return (skin - neutral).astype(np.float32), diag


def vertex_error(d, res):
    rec = np.einsum("fk,knc->fnc", res["coeffs"], res["basis"])
    return np.linalg.norm(rec - d, axis=2)


def streamed(d, bound, max_rank=128, chunk=256, feed=25):
    sb = _core.StreamingBasis(d.shape[1], bound, max_rank, chunk)
    for a in range(0, len(d), feed):
        sb.add(d[a:a + feed])
    return sb.finish()


def test_a_short_take_matches_the_in_memory_basis():
    d, diag = solved_take(200)
    bound = BOUND * diag
    full = _core.svd_basis(d, bound, 128)
    res = streamed(d, bound)  # one chunk: the whole take analysed at once
    assert full["bound_met"] and res["bound_met"]
    assert res["rank"] <= SHORT_TAKE_EXTRA * full["rank"]  # greedy directions: a few more
    err = vertex_error(d, res)
    assert err.max() <= bound * (1 + 1e-4)
    assert err.max() == pytest.approx(res["max_error"], rel=1e-4)
    # The same shapes: the in-memory reconstruction lies in the streaming span, to the bound.
    q, _ = np.linalg.qr(res["basis"].reshape(res["rank"], -1).T)
    rec = np.einsum("fk,knc->fnc", full["coeffs"], full["basis"]).reshape(len(d), -1)
    outside = rec - (rec @ q) @ q.T
    assert np.linalg.norm(outside.reshape(len(d), -1, 3), axis=2).max() < 2 * bound


def test_a_long_take_holds_the_bound_on_every_frame_with_few_more_shapes():
    d, diag = solved_take(900)
    bound = BOUND * diag
    full = _core.svd_basis(d, bound, 128)
    res = streamed(d, bound, chunk=128)  # seven chunks
    err = vertex_error(d, res)
    assert res["bound_met"]
    assert err.max() <= bound * (1 + 1e-4)
    assert err.mean() == pytest.approx(res["mean_error"], rel=1e-3)
    assert res["rank"] <= 1.3 * full["rank"] + 2, (res["rank"], full["rank"])


def test_a_rank_cap_keeps_every_frame_and_says_the_bound_is_missed():
    d, diag = solved_take(300)
    res = streamed(d, BOUND * diag / 10, max_rank=6)
    assert res["rank"] == 6 and not res["bound_met"]
    assert res["coeffs"].shape == (300, 6)
    assert vertex_error(d, res).max() == pytest.approx(res["max_error"], rel=1e-4)


PEAK_SCRIPT = """
import json, resource, sys
import numpy as np
from fapmuscle.core import _core
from fapmuscle.samplehead import generate
from fapmuscle.samplehead.take import take_track
frames, vertices = int(sys.argv[1]), int(sys.argv[2])
h = generate(vertices=vertices)
rig = _core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                    parts=h.parts)
neutral = np.asarray(h.skin_vertices)
values = take_track(frames).values
sb = _core.StreamingBasis(len(neutral), 2e-4 * float(np.linalg.norm(np.ptp(neutral, axis=0))))
rig.evaluate(np.zeros(68))
for f in range(frames):
    sb.add((rig.evaluate(values[f])["skin"] - neutral).astype(np.float32)[None])
res = sb.finish()
print(json.dumps(dict(peak_kb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
                      rank=int(res["rank"]), met=bool(res["bound_met"]))))
"""


def _peak(frames, vertices):
    out = subprocess.run([sys.executable, "-c", PEAK_SCRIPT, str(frames), str(vertices)],
                         capture_output=True, text=True, check=True,
                         env={"PYTHONPATH": ":".join(sys.path)})
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_memory_stays_flat_as_the_take_grows():
    vertices, short_frames, long_frames = 5000, 600, 2400  # both past the builder's two chunks
    short, long_ = _peak(short_frames, vertices), _peak(long_frames, vertices)
    assert short["met"] and long_["met"]
    grown_mb = (long_["peak_kb"] - short["peak_kb"]) / 1024
    kept_mb = (long_frames - short_frames) * vertices * 3 * 4 / 2**20  # keeping the extra frames
    assert grown_mb < kept_mb / 3, (grown_mb, kept_mb)


def test_a_frame_with_nan_is_refused_by_name_and_the_builder_goes_on():
    d, diag = solved_take(30)
    sb = _core.StreamingBasis(d.shape[1], BOUND * diag)
    sb.add(d[:10])
    bad = d[10:12].copy()
    bad[1, 5, 2] = np.nan
    with pytest.raises(ValueError, match="frame 11"):
        sb.add(bad)
    sb.add(d[10:])
    res = sb.finish()
    assert res["coeffs"].shape[0] == 30 and res["bound_met"]


def test_a_bound_finer_than_float_is_missed_but_not_blamed_on_the_shape_cap():
    d, _ = solved_take(100)
    res = streamed(d, 0.0)
    assert not res["bound_met"] and not res["capped"]
    assert res["rank"] < 128
