"""Feature-point detection on arbitrary face meshes (numpy only, no bpy, no native module).

check_mesh: what is wrong with a mesh, in plain words. find_face_frame: the rotation into
Blender's face frame. detect_feature_points: the MPEG-4 feature points the FAPs need, with a
confidence each. cut_mouth: open joined lips along the detected lip line."""

from .check import check_mesh
from .cut import cut_mouth
from .frame import find_face_frame
from .points import detect_feature_points

__all__ = ["check_mesh", "find_face_frame", "detect_feature_points", "cut_mouth"]
