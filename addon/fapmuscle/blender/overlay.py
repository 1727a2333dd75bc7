"""Viewport overlay of the active face: feature points as small labelled markers, the muscles of
one FAP group (the Rig panel's choice) as lines v1 -> v2, those of the active muscle's FAP
highlighted, and the active muscle's cone (zone angle phi out to the falloff end rf).
Drawn with gpu/blf from SpaceView3D draw handlers, which are not installed in background runs."""

import bpy
import numpy as np
from mathutils import Vector

from . import compat, rig_store
from .properties import FAP_GROUP

CLASSES = ()
REGISTER_ORDER = 80
POINT_COLOR = (1.0, 0.75, 0.1, 1.0)
LOW_CONF_COLOR = (1.0, 0.2, 0.2, 1.0)
MUSCLE_COLOR = (0.9, 0.25, 0.35, 0.5)
HIGHLIGHT_COLOR = (1.0, 0.85, 0.2, 1.0)  # the muscles of the active muscle's FAP
ACTIVE_COLOR = (0.3, 0.9, 1.0, 1.0)
MUSCLE_WIDTH, HIGHLIGHT_WIDTH = 1.5, 3.0
_handles = []


def _active_face(context):
    obj = context.object
    if obj is None or obj.type != "MESH" or not obj.visible_get():
        return None
    rig = obj.fapmuscle
    return obj if len(rig.feature_points) or len(rig.muscles) else None


def point_positions(obj):
    """{fdp: world position} following the preview (the shape key) for points on skin vertices."""
    rig = obj.fapmuscle
    keys = obj.data.shape_keys
    kb = keys.key_blocks.get(rig_store.PREVIEW_KEY) if keys is not None else None
    m = obj.matrix_world
    out = {}
    for fp in rig.feature_points:
        on_skin = kb is not None and fp.object == "skin" and 0 <= fp.vertex < len(kb.data)
        co = kb.data[fp.vertex].co if on_skin else fp.co
        out[fp.fdp] = (m @ Vector(co), fp.confidence)
    return out


def muscle_segments(obj):
    """World line pairs (2k, 3): (the chosen FAP group's other muscles, the muscles of the active
    muscle's FAP, the active muscle's cone)."""
    rig = obj.fapmuscle
    group = int(rig.muscle_group)
    active = rig.muscles[rig.active_muscle] if 0 <= rig.active_muscle < len(rig.muscles) else None
    shown = [m for m in rig.muscles if FAP_GROUP.get(m.fap) == group]
    lit = [active is not None and m.fap == active.fap for m in shown]
    cone = np.zeros((0, 3))
    if active is not None and FAP_GROUP.get(active.fap) == group:
        cone = rig_store.face_to_world(obj, cone_lines(np.array(active.v1), np.array(active.v2),
                                                       active.phi, active.rf))
    return (_lines(obj, [m for m, h in zip(shown, lit) if not h]),
            _lines(obj, [m for m, h in zip(shown, lit) if h]), cone)


def _lines(obj, muscles):
    if not muscles:
        return np.zeros((0, 3))
    lines = np.empty((2 * len(muscles), 3))
    lines[0::2] = rig_store.face_to_world(obj, np.array([m.v1 for m in muscles], np.float64))
    lines[1::2] = rig_store.face_to_world(obj, np.array([m.v2 for m in muscles], np.float64))
    return lines


def cone_lines(v1, v2, phi, rf, n=16):
    """Segments outlining the cone from v1 along v1->v2, half-angle phi/2, out to distance rf."""
    axis = v2 - v1
    length = np.linalg.norm(axis)
    if length == 0 or rf <= 0:
        return np.zeros((0, 3))
    axis /= length
    ref = np.array([1.0, 0, 0]) if abs(axis[0]) < 0.9 else np.array([0, 1.0, 0])
    u = np.cross(axis, ref)
    u /= np.linalg.norm(u)
    w = np.cross(axis, u)
    half = min(phi / 2, np.pi / 2 - 1e-3)
    centre = v1 + axis * rf * np.cos(half)
    radius = rf * np.sin(half)
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = centre + radius * (np.outer(np.cos(t), u) + np.outer(np.sin(t), w))
    segs = [np.stack([ring, np.roll(ring, -1, axis=0)], 1).reshape(-1, 3)]
    spokes = ring[:: n // 4]
    segs.append(np.stack([np.repeat(v1[None], len(spokes), 0), spokes], 1).reshape(-1, 3))
    return np.concatenate(segs)


def _draw_3d():
    import gpu
    from gpu_extras.batch import batch_for_shader

    context = bpy.context
    obj = _active_face(context)
    if obj is None:
        return
    rig = obj.fapmuscle
    shader = compat.uniform_color_shader()
    gpu.state.blend_set("ALPHA")
    gpu.state.depth_test_set("NONE")
    if rig.show_muscles and len(rig.muscles):
        others, lit, cone = muscle_segments(obj)
        for segs, color, width in ((others, MUSCLE_COLOR, MUSCLE_WIDTH),
                                   (lit, HIGHLIGHT_COLOR, HIGHLIGHT_WIDTH),
                                   (cone, ACTIVE_COLOR, MUSCLE_WIDTH)):
            if len(segs):
                gpu.state.line_width_set(width)
                batch = batch_for_shader(shader, "LINES", {"pos": segs.astype(np.float32).tolist()})
                shader.bind()
                shader.uniform_float("color", color)
                batch.draw(shader)
        gpu.state.line_width_set(1.0)
    if rig.show_points and len(rig.feature_points):
        pts = point_positions(obj)
        gpu.state.point_size_set(7.0)
        for low in (False, True):
            sel = [tuple(p) for p, c in pts.values() if (c < 0.5) == low]
            if sel:
                batch = batch_for_shader(shader, "POINTS", {"pos": sel})
                shader.bind()
                shader.uniform_float("color", LOW_CONF_COLOR if low else POINT_COLOR)
                batch.draw(shader)
    gpu.state.depth_test_set("NONE")
    gpu.state.blend_set("NONE")


def _draw_labels():
    import blf
    from bpy_extras.view3d_utils import location_3d_to_region_2d

    context = bpy.context
    obj = _active_face(context)
    if obj is None or not obj.fapmuscle.show_points:
        return
    font = 0
    compat.blf_size(font, 11)
    for fdp, (co, conf) in point_positions(obj).items():
        p = location_3d_to_region_2d(context.region, context.region_data, co)
        if p is None:
            continue
        blf.color(font, *(LOW_CONF_COLOR if conf < 0.5 else POINT_COLOR))
        blf.position(font, p[0] + 6, p[1] + 4, 0)
        blf.draw(font, fdp)


def register_extra():
    if bpy.app.background:
        return
    st = bpy.types.SpaceView3D
    _handles.append(st.draw_handler_add(_draw_3d, (), "WINDOW", "POST_VIEW"))
    _handles.append(st.draw_handler_add(_draw_labels, (), "WINDOW", "POST_PIXEL"))


def unregister_extra():
    for h in _handles:
        bpy.types.SpaceView3D.draw_handler_remove(h, "WINDOW")
    _handles.clear()
