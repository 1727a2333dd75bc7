"""Inside Blender: import a sample-head OBJ (written by `fapmuscle sample-head`) and save a .blend
with the skin and each part as its own named object, transforms applied (Blender axes in the
vertices), smooth shading and simple materials.

    PYTHONPATH=addon:sample_scenes blender -b --factory-startup --python-exit-code 1 \
        --python sample_scenes/samplehead_blend.py -- HEAD.obj HEAD.blend

(`bin/fapmuscle sample-head --blend` runs it so.)
"""

import sys

import bpy
from mathutils import Matrix

import head_shading

OBJECTS = ["skin", "eyeball_l", "eyeball_r", "teeth_upper", "teeth_lower", "tongue"]
# material name -> (roughness, subsurface weight)
SURFACE = {"mouth": (0.6, 0.0),
           "sclera": (0.25, 0.0), "iris": (0.3, 0.0), "pupil": (0.2, 0.0), "teeth": (0.35, 0.0),
           "tongue": (0.4, 0.0)}


def import_head(obj_path):
    """Import the OBJ into the current scene; returns {name: object} for the head's objects."""
    before = set(bpy.data.objects)
    bpy.ops.wm.obj_import(filepath=str(obj_path))
    objs = {o.name: o for o in bpy.data.objects if o not in before}
    missing = [n for n in OBJECTS if n not in objs]
    if missing:
        raise RuntimeError(f"{obj_path}: objects {missing} are missing (is it a sample-head OBJ?)")
    for o in objs.values():
        # the importer rotates Y-up files on the object; bake it so vertices are in Blender axes
        o.data.transform(o.matrix_world)
        o.matrix_world = Matrix.Identity(4)
        o.data.polygons.foreach_set("use_smooth", [True] * len(o.data.polygons))
    for mat in {m for o in objs.values() for m in o.data.materials if m}:
        tune_material(mat)
    head_shading.shade_skin(objs["skin"].data.materials["skin"])
    return objs


def tune_material(mat):
    rough, sss = SURFACE.get(mat.name.split(".")[0], (0.5, 0.0))
    mat.use_nodes = True
    bsdf = next((n for n in mat.node_tree.nodes if n.type == "BSDF_PRINCIPLED"), None)
    if bsdf is None:
        return
    bsdf.inputs["Roughness"].default_value = rough
    if "Specular" in bsdf.inputs:
        bsdf.inputs["Specular"].default_value = 0.35
    if sss and "Subsurface" in bsdf.inputs:
        bsdf.inputs["Subsurface"].default_value = sss
        bsdf.inputs["Subsurface Radius"].default_value = (0.004, 0.0015, 0.001)
        bsdf.inputs["Subsurface Color"].default_value = bsdf.inputs["Base Color"].default_value


def main(argv):
    if len(argv) != 2:
        raise SystemExit("usage: samplehead_blend.py -- HEAD.obj HEAD.blend")
    obj_path, blend_path = argv
    bpy.ops.wm.read_homefile(use_empty=True)
    import_head(obj_path)
    bpy.ops.wm.save_as_mainfile(filepath=str(blend_path))
    print(f"FAPMUSCLE-OUT: wrote {blend_path}")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
