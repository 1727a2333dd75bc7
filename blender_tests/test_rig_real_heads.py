"""Rigging the heads users bring, without editing their meshes: ICT's head as ONE object of 56
loose parts (the skin alone is rigged, eyeballs and teeth are the core's parts, lashes and shells
ride on the skin) with its reference points given, and MakeHuman's standing character (separate
part objects), whose body stays exactly still while its face moves."""

import json
import tempfile
from collections import Counter
from pathlib import Path

import bpy
import numpy as np

import real_heads
from support import SHARED, shared_file

from fapmuscle.blender import rig_store, workflow  # noqa: E402
from fapmuscle.blender.jobs.rig import rig_face  # noqa: E402
from fapmuscle.blender.properties import LOW_LEVEL_FAPS  # noqa: E402

FAP = {f["number"]: f["name"] for f in LOW_LEVEL_FAPS}


def _mesh_co(ob):
    co = np.empty(len(ob.data.vertices) * 3, dtype=np.float32)
    ob.data.vertices.foreach_get("co", co)
    return co.reshape(-1, 3)


def _preview(ob):
    kb = ob.data.shape_keys.key_blocks[rig_store.PREVIEW_KEY]
    co = np.empty(len(kb.data) * 3, dtype=np.float32)
    kb.data.foreach_get("co", co)
    return co.reshape(-1, 3)


def _pose(obj, faps):
    """The preview keys of obj and its part objects at {fap number: value}, minus the neutral."""
    values = np.zeros(68)
    for n, v in faps.items():
        values[n - 1] = v
    rig_store.apply_positions(obj, rig_store.face_rig(obj).evaluate(values))
    moved = {ob.name: np.linalg.norm(_preview(ob) - _mesh_co(ob), axis=1)
             for ob in [obj, *rig_store.rig_parts(obj).values()]}
    rig_store.reset_preview(obj)
    return moved


def _pieces(obj, kind):
    """Vertex indices of the face object's loose parts of `kind`."""
    from fapmuscle.blender import parts_store

    pieces, kinds, _ = parts_store.pieces_and_kinds(obj)
    own = [p.index for p, k in zip(pieces, kinds) if k == kind and p.source == obj.name]
    return np.concatenate(own) if own else np.zeros(0, dtype=np.int64)


def test_ict_one_object_with_its_reference_points():
    path = shared_file(real_heads.ICT)
    with tempfile.TemporaryDirectory() as tmp:
        fp = Path(tmp) / "fp.json"
        real_heads.write_ict_points(SHARED / "data", fp)
        obj, report = rig_face(str(path), fp_file=str(fp))
    before = _mesh_co(obj).copy()
    kinds = Counter(p["kind"] for p in report["parts"].values())
    assert kinds == {"skin": 1, "gums": 1, "tongue": 1, "teeth_upper": 16, "teeth_lower": 16,
                     "eyeball_l": 2, "eyeball_r": 2, "shell": 6, "lashes": 12}, kinds
    assert all(p["object"] == obj.name for p in report["parts"].values())
    face = rig_store.face_rig(obj)
    skin = _pieces(obj, "skin")
    assert face.core.vertex_count < len(skin) == 14062, "the rig's skin is not the skin part"
    assert set(face.eye_centers) == {"eyeball_l", "eyeball_r"}, "the eyeballs are not parts"

    lid = _pose(obj, {19: 600})[obj.name]  # close the upper left eyelid
    lashes, shells = _pieces(obj, "lashes"), _pieces(obj, "shell")
    assert lid[lashes].max() > 0.3 * lid[skin].max(), "the lashes do not follow the lid"
    assert lid[shells].max() > 0, "the eye shells do not follow the lid"
    for kind in ("teeth_upper", "teeth_lower", "eyeball_l", "eyeball_r"):
        assert lid[_pieces(obj, kind)].max() == 0, f"the {kind} moved with an eyelid"
    gums = lid[_pieces(obj, "gums")].max()  # they ride on the mouth socket, which a lid leaves
    assert gums < 0.01 * lid[skin].max(), f"the gums moved {gums} with an eyelid"

    tip = _pose(obj, {44: 400})[obj.name]  # raise the tongue's tip: the tongue cut out of the gums
    tongue = _pieces(obj, "tongue")
    assert tip[tongue].max() > 0.2, "the tongue does not follow its FAPs"
    own = np.setdiff1d(tongue, _pieces(obj, "gums"))  # (the ring they meet along is the gums')
    assert (tip[own] > 1e-6).mean() > 0.9, "part of the tongue stays behind"
    assert tip[np.setdiff1d(_pieces(obj, "gums"), tongue)].max() < 1e-9, "the gums moved"
    assert tip[skin].max() < 1e-9

    look = _pose(obj, {23: 50000})[obj.name]  # the left eyeball turns
    assert look[_pieces(obj, "eyeball_l")].min() > 0 and look[_pieces(obj, "eyeball_r")].max() == 0
    assert look[skin].max() < 1e-9 and look[lashes].max() < 1e-9, "the eyeball moved the lids"

    cropped = np.setdiff1d(skin, face.layout.skin_index)
    turn = _pose(obj, {48: 20000})[obj.name]  # the head pitches
    assert len(cropped) and turn[cropped].max() == 0, "the bust below the neck moved"
    assert turn[_pieces(obj, "teeth_upper")].min() > 0 and turn[lashes].min() > 0
    assert np.array_equal(_mesh_co(obj), before), "rigging edited the mesh itself"

    entry = next(p for p in obj.fapmuscle.parts if p.kind == "lashes")
    moving = np.arange(entry.first, entry.first + entry.count)
    entry.kind = "still"  # the user reassigns one lash strip: it stays where it is
    assert _pose(obj, {19: 600})[obj.name][moving].max() == 0


def test_makehuman_character_body_stays_still():
    path = shared_file(real_heads.MAKEHUMAN)
    with tempfile.TemporaryDirectory() as tmp:
        fp = Path(tmp) / "fp.json"
        points, mid, es = real_heads.write_makehuman_points(SHARED / "data", fp)
        out, rep = Path(tmp) / "mh.blend", Path(tmp) / "mh.json"
        from fapmuscle.blender.jobs import rig as rig_job

        rig_job.main(str(path), str(out), json_out=str(rep), fp_file=str(fp))
        report = json.loads(rep.read_text())
    obj = bpy.data.objects["body"]
    kinds = {p["object"]: p["kind"] for p in report["parts"].values()}
    assert kinds == {"body": "skin", "eye_l": "eyeball_l", "eye_r": "eyeball_r",
                     "teeth_upper": "teeth_upper", "teeth_lower": "teeth_lower",
                     "tongue": "tongue", "lashes": "lashes"}, kinds
    assert obj.fapmuscle.eyeball_l.name == "eye_l" and obj.fapmuscle.tongue.name == "tongue"
    assert "object:lashes" in rig_store.rig_parts(obj)
    world = rig_store.transform(_mesh_co(obj), np.array(obj.matrix_world))
    below_neck = world[:, 2] < points["2.1"][2] - 0.6 * (mid[2] - points["2.1"][2])
    assert below_neck.mean() > 0.6, "expected most of the body below the neck"
    moved = _pose(obj, {3: 400, 19: 600, 48: 20000})  # jaw, upper left lid, head pitch
    assert moved["body"][below_neck].max() == 0, "the body moved"
    assert moved["body"].max() > 0.05 * es
    for part in ("teeth_lower", "tongue", "eyeball_l", "object:lashes"):
        ob = rig_store.rig_parts(obj)[part]
        assert moved[ob.name].min() > 0, f"{part} did not move"
    workflow.reset(obj)
    bpy.data.objects.remove(bpy.data.objects["eye_l"])  # a part object deleted: its entry is
    rig_store.touch(obj)                                # stale, the body stays the skin
    assert "eyeball_l" not in rig_store.rig_parts(obj)
    assert set(rig_store.face_rig(obj).layout.parts) == {"eyeball_r", "teeth_upper", "teeth_lower",
                                                         "tongue"}
    assert len(_pieces(obj, "skin")) == len(obj.data.vertices)


def test_check_face_mesh_groups_its_findings():
    """ICT's head: one line per kind of finding; its 56 loose parts are named, not a problem,
    and no part's own opening (eyeballs, teeth) is reported as a hole to fill."""
    from fapmuscle.blender import compat, mesh_check

    compat.import_obj(str(shared_file(real_heads.ICT)))
    obj = next(o for o in bpy.context.scene.objects if o.type == "MESH")
    findings, _ = mesh_check.check(obj)
    codes = [f["code"] for f in findings]
    assert len(codes) == len(set(codes)), codes
    loose = next(f for f in findings if f["code"] == "loose_parts")
    assert loose["severity"] == "info" and "56 loose parts" in loose["message"], loose
    assert "holes" not in codes and not any("fill" in f["message"] + f["fix"] for f in findings)


class _Layout:
    """Records the labels a panel draws."""

    def __init__(self, labels):
        self.labels = labels

    def column(self, align=False):
        return self

    def label(self, text="", icon="NONE"):
        self.labels.append(text)


def test_long_findings_wrap():
    from types import SimpleNamespace

    from fapmuscle.blender import panels

    text = "56 loose parts, each moved as what it is: " + ", ".join(["32 teeth"] * 12)
    context = SimpleNamespace(region=SimpleNamespace(width=300),
                              preferences=SimpleNamespace(view=SimpleNamespace(ui_scale=1.0)))
    labels = []
    panels.wrapped(_Layout(labels), context, text, "INFO")
    assert len(labels) > 1 and " ".join(labels) == text
    assert max(len(s) for s in labels) <= 300 / panels.CHAR_WIDTH
