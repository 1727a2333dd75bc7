"""check_mesh: each problem found and named in plain words, on real faces and broken copies."""

import numpy as np
import pytest

from fapmuscle.detect import check_mesh
from fapmuscle.errors import FapmuscleError
from test_detect_support import candide, mediapipe, rotation, sample_heads  # noqa: F401 (fixture)


def codes(problems):
    return {p["code"]: p for p in problems}


@pytest.fixture(scope="module")
def head(sample_heads):
    h = sample_heads[(5000, "default")]
    return h.skin_vertices, [list(p) for p in h.skin_polygons], h


def test_sample_head_is_clean(head):
    V, F, _ = head
    assert check_mesh(V, F) == []


def test_mediapipe_has_joined_lips(shared_data):
    V, F, _ = mediapipe(shared_data)
    found = codes(check_mesh(V, F))
    assert set(found) == {"no_mouth_opening"}
    assert "joined" in found["no_mouth_opening"]["message"]


def test_candide_winding_and_unused_vertices(shared_data):
    V, F, _ = candide(shared_data, shared_data.parent / "mpeg4" / "fap_table.csv")
    found = codes(check_mesh(V, F))
    assert "inconsistent_winding" in found and "unused_vertices" in found
    # Candide-3 lists 9 midline vertices twice and uses only one copy of each
    assert found["unused_vertices"]["elements"] == [4, 35, 36, 37, 38, 39, 41, 42, 43]
    flipped = found["inconsistent_winding"]["elements"]
    assert 0 < len(flipped) < len(F) / 2


def test_loose_parts_name_their_sizes(head):
    V, F, h = head
    eye_v, eye_p = h.parts["eyeball_l"]
    V2 = np.vstack([V, eye_v])
    F2 = F + [[i + len(V) for i in p] for p in eye_p]
    p = codes(check_mesh(V2, F2))["loose_parts"]
    assert f"{len(V)}, {len(eye_v)} vertices" in p["message"]
    assert p["elements"] == list(range(len(V), len(V) + len(eye_v)))


def test_non_manifold_zero_length_and_degenerate(head):
    V, F, _ = head
    a, b = F[100][0], F[100][1]
    V2 = np.vstack([V, V[a] + [0.0, 0.0, 0.01], V[a]])
    n = len(V)
    F2 = F + [[a, b, n], [a, n + 1, b], [b, b, a]]
    found = codes(check_mesh(V2, F2))
    assert [min(a, b), max(a, b)] in found["non_manifold_edges"]["elements"]
    assert [a, n + 1] in found["zero_length_edges"]["elements"]
    assert len(F2) - 1 in found["degenerate_polygons"]["elements"]


def test_hole_in_the_cheek_is_named(head):
    V, F, h = head
    cheek = h.feature_points["5.1"]["vertex"]
    F2 = [p for p in F if cheek not in p]
    found = codes(check_mesh(V, F2))
    assert "holes" in found and cheek not in found["holes"]["elements"]
    ring = {v for p in F if cheek in p for v in p} - {cheek}
    assert set(found["holes"]["elements"]) <= ring


def test_orientation_is_reported(head):
    V, F, _ = head
    found = codes(check_mesh(V @ rotation("x", -90).T, F))
    assert "+Z" in found["orientation"]["message"]


def test_bad_polygons_raise():
    with pytest.raises(FapmuscleError, match="polygon 0 has 2 corners"):
        check_mesh(np.zeros((3, 3)), [[0, 1]])
    assert codes(check_mesh(np.zeros((3, 3)), []))["no_polygons"]


def test_winding_and_components_per_patch(head):
    """Two loose copies of the head, some polygons of each reversed: every patch keeps its
    first polygon's winding, the reversed ones (the fewer) are reported, labels count up."""
    from fapmuscle.detect import mesh

    V0, P, _ = head
    n = len(V0)
    rng = np.random.default_rng(3)
    rev = rng.random(2 * len(P)) < 0.2
    rev[0] = rev[len(P)] = False
    both = P + [[v + n for v in p] for p in P]
    mixed = [p[::-1] if r else p for p, r in zip(both, rev)]
    assert np.array_equal(mesh.winding_flips(mixed), rev)
    assert mesh.orient_polygons(mixed) == both
    labels, count = mesh.components(2 * n + 1, mixed)
    assert count == 2 and labels[-1] == -1
    used = labels[:n] >= 0
    assert set(labels[:n][used]) == {0} and set(labels[n:2 * n][used]) == {1}
    V = np.vstack([V0, V0 + 10.0])
    found = {p["code"]: p for p in check_mesh(V, mixed)}
    assert found["inconsistent_winding"]["elements"] == np.flatnonzero(rev).tolist()
