"""Out to engines: the rigged sample head with its ARKit shapes, exported by Blender's glTF
exporter, carries the 52 shapes as morph targets named as Apple names them (the face), and the
part objects carry the shapes that move them. The .glb is read back from its JSON chunk."""

import json
import struct
import tempfile
from pathlib import Path

import bpy

from test_arkit import _baked

TMP = Path(tempfile.mkdtemp(prefix="fapmuscle_arkit_gltf_"))
GLB_MAGIC, JSON_CHUNK = b"glTF", b"JSON"


def _glb_json(path):
    """The glTF JSON of a .glb: a 12-byte header, then the JSON chunk (length, type, bytes)."""
    data = path.read_bytes()
    magic, _, length = struct.unpack_from("<4sII", data, 0)
    assert magic == GLB_MAGIC and length == len(data), (magic, length, len(data))
    size, kind = struct.unpack_from("<I4s", data, 12)
    assert kind == JSON_CHUNK, kind
    return json.loads(data[20:20 + size])


def _morphs(gltf):
    """{node name: (target names, target count of each primitive)} for the meshes with targets."""
    out = {}
    for node in gltf.get("nodes", []):
        if "mesh" not in node:
            continue
        mesh = gltf["meshes"][node["mesh"]]
        names = mesh.get("extras", {}).get("targetNames", [])
        counts = [len(p.get("targets", [])) for p in mesh["primitives"]]
        if names or any(counts):
            out[node["name"]] = (names, counts)
    return out


def test_gltf_export_carries_the_52_shapes_as_named_morph_targets():
    from fapmuscle.arkit.table import NAMES
    from fapmuscle.blender import rig_store

    obj = _baked()
    path = TMP / "face.glb"
    assert bpy.ops.export_scene.gltf(filepath=str(path), export_format="GLB",
                                     export_morph=True, export_apply=False) == {"FINISHED"}
    morphs = _morphs(_glb_json(path))
    for ob in (obj, *rig_store.rig_parts(obj).values()):
        key = ob.data.shape_keys if ob.type == "MESH" else None
        if key is None:
            continue
        keys = [kb.name for kb in key.key_blocks if kb != key.reference_key]  # the basis is none
        names, counts = morphs[ob.name]
        assert names == keys, (ob.name, names)  # each key a target, in the key order
        assert counts and all(c == len(keys) for c in counts), (ob.name, counts)
        assert set(names) - set(NAMES) <= {rig_store.PREVIEW_KEY}, (ob.name, names)
    face = [n for n in morphs[obj.name][0] if n != rig_store.PREVIEW_KEY]
    assert face == list(NAMES), face  # all 52 on the face, Apple's names, the table's order
    lower = rig_store.rig_parts(obj)["teeth_lower"].name
    assert "jawOpen" in morphs[lower][0]
