"""find_face_frame: the rotation into Blender's face frame, from the mesh alone."""

import numpy as np
import pytest

from fapmuscle.detect import find_face_frame
from fapmuscle.errors import FapmuscleError
from test_detect_support import candide, mediapipe, rotation, sample_heads  # noqa: F401

ROOT_CSV = "mpeg4/fap_table.csv"  # beside data/ in the shared folder

POSES = {
    "as-is": np.eye(3),
    "obj-y-up-x100": rotation("x", -90) * 100.0,  # Blender -> OBJ axes (face along +Z), scaled
    "tilted-x0.01": rotation("z", 73) @ rotation("x", 31) * 0.01,
    "backwards": rotation("z", 180),
}


def angle_to_identity(R, M):
    """Angle (deg) between the found rotation and the true one for vertices V @ M.T."""
    true = np.linalg.inv(M / np.cbrt(np.linalg.det(M)))
    E = np.asarray(R) @ np.linalg.inv(true)
    return np.degrees(np.arccos(np.clip((np.trace(E) - 1) / 2, -1, 1)))


@pytest.fixture(scope="module")
def faces(shared_data):
    V, F, _ = mediapipe(shared_data)
    Vc, Fc, _ = candide(shared_data, shared_data.parent / ROOT_CSV)
    return {"mediapipe": (V, F), "candide3": (Vc, Fc)}


@pytest.mark.parametrize("pose", sorted(POSES))
@pytest.mark.parametrize("face", ["mediapipe", "candide3"])
def test_frame_of_shared_faces(faces, face, pose):
    V, F = faces[face]
    M = POSES[pose]
    fr = find_face_frame(V @ M.T, F)
    assert angle_to_identity(fr["R"], M) < 8.0
    assert np.allclose(np.asarray(fr["R"]) @ np.asarray(fr["R"]).T, np.eye(3), atol=1e-9)
    width = np.ptp(V[:, 0]) * abs(np.cbrt(np.linalg.det(M)))
    assert fr["scale"] == pytest.approx(width, rel=0.1)
    assert 0.0 <= fr["confidence"] <= 1.0


def test_forward_names_the_axis(faces):
    V, F = faces["mediapipe"]
    M = POSES["obj-y-up-x100"]
    assert find_face_frame(V @ M.T, F)["forward"] == "+Z"
    assert find_face_frame(V, F)["forward"] == "-Y"


def test_forward_override_is_obeyed(faces):
    V, F = faces["mediapipe"]
    M = POSES["obj-y-up-x100"]
    fr = find_face_frame(V @ M.T, F, forward="+Z")
    assert angle_to_identity(fr["R"], M) < 1e-3
    assert fr["forward"] == "+Z" and fr["confidence"] == 1.0
    with pytest.raises(FapmuscleError, match="forward axis"):
        find_face_frame(V, F, forward="up")


def test_sample_head_frame_in_poses(sample_heads):
    for key, head in sample_heads.items():
        for pose, M in POSES.items() if key[0] == 5000 else [("as-is", np.eye(3))]:
            fr = find_face_frame(head.skin_vertices @ M.T, head.skin_polygons)
            assert angle_to_identity(fr["R"], M) < 5.0, (key, pose)


def test_bad_input_is_named():
    with pytest.raises(FapmuscleError, match=r"\(N, 3\)"):
        find_face_frame(np.zeros((4, 2)), [[0, 1, 2]])
    with pytest.raises(FapmuscleError, match="polygon 1 uses vertex 9"):
        find_face_frame(np.zeros((4, 3)), [[0, 1, 2], [0, 2, 9]])
    with pytest.raises(FapmuscleError, match="vertex 2 has a non-finite"):
        find_face_frame(np.array([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]]), [[0, 1, 2]])
