"""Shape parameters of the sample head: each moves what its name says and keeps the mesh sound."""

import numpy as np
import pytest
from test_sample_head_checks import boundary_loops, edges

from fapmuscle.samplehead import generate


def co(h, k):
    return np.array(h.feature_points[k]["co"])


@pytest.fixture(scope="module")
def base():
    return generate(4000)


def test_unknown_or_bad_shape_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown shape parameter 'nose'"):
        generate(2000, {"nose": 1.2})
    with pytest.raises(ValueError, match="outside"):
        generate(2000, {"nose_length": 5})
    with pytest.raises(ValueError, match="vertices"):
        generate(10)
    with pytest.raises(ValueError, match="integer"):
        generate(2000.5)


def test_default_shape_is_all_ones(base):
    same = generate(4000, {k: 1.0 for k in ("face_width", "jaw_width", "nose_length", "lip_thickness",
                                            "eye_spacing")})
    assert np.array_equal(same.skin_vertices, base.skin_vertices)


@pytest.mark.parametrize("name,measure", [
    ("eye_spacing", lambda h: co(h, "3.5")[0] - co(h, "3.6")[0]),
    ("nose_length", lambda h: co(h, "3.5")[2] - co(h, "9.15")[2]),
    ("lip_thickness", lambda h: co(h, "8.1")[2] - co(h, "8.2")[2]),
    ("face_width", lambda h: co(h, "5.3")[0] - co(h, "5.4")[0]),
    ("jaw_width", lambda h: co(h, "2.13")[0] - co(h, "2.14")[0]),
])
def test_each_parameter_moves_its_feature(base, name, measure):
    big = generate(4000, {name: 1.3})
    small = generate(4000, {name: 0.75})
    assert measure(small) < measure(base) < measure(big)


@pytest.mark.parametrize("shape", [{"face_width": 1.3, "eye_spacing": 0.85}, {"jaw_width": 0.7, "nose_length": 1.4},
                                   {"lip_thickness": 1.5, "eye_spacing": 1.2}])
def test_shaped_heads_stay_manifold_with_intact_lids(shape):
    h = generate(6000, shape)
    und, dire = edges(h.skin_polygons)
    assert max(und.values()) == 2 and max(dire.values()) == 1
    assert len(boundary_loops(h.skin_polygons)) == 4
    for eye in ("eyeball_l", "eyeball_r"):
        c, r = np.array(h.part_info[eye]["center"]), h.part_info[eye]["radius"]
        assert np.linalg.norm(h.skin_vertices - c, axis=1).min() >= r
