"""Inside Blender: the sample head's skin shader. The OBJ's vertex colours hold the hair, brow
and lip masks (fapmuscle.samplehead.materials: a signed distance from each edge per channel);
the shader cuts each at its edge with a soft step, so the borders run smoothly through the
polygons, and draws the lips' vermilion border as a pale line just outside the red."""


import bpy

from fapmuscle.samplehead.materials import COLORS, MASK_RANGE, MASKS

COLOR_ATTRIBUTE = "Color"  # what Blender's OBJ importer names the vertex colours
DEG = 3.14159265 / 180
SOFTNESS = {"hair": 1.2 * DEG, "brows": 0.9 * DEG, "lips": 0.25 * DEG}  # width of each edge
BORDER = (0.2 * DEG, 0.9 * DEG)  # the vermilion border: from this far outside the red to this
BORDER_LIGHTEN = 1.35  # the border's colour against the skin's
BORDER_WEIGHT = 0.55
ROUGHNESS = {"skin": 0.5, "hair": 0.85, "brows": 0.9, "lips": 0.35}


def _level(distance):
    """The channel value at a signed distance from a mask's edge (materials.encode), as the
    shader reads it: the OBJ importer takes vertex colours for sRGB and stores them linear."""
    c = 0.5 + distance / (2 * MASK_RANGE)
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def _step(tree, value, lo, hi):
    """0 below distance lo, 1 above hi, smooth between (a Map Range node)."""
    node = tree.nodes.new("ShaderNodeMapRange")
    node.interpolation_type = "SMOOTHSTEP"
    node.inputs["From Min"].default_value = _level(lo)
    node.inputs["From Max"].default_value = _level(hi)
    tree.links.new(value, node.inputs["Value"])
    return node.outputs["Result"]


def _mix(tree, factor, a, b, blend="MIX"):
    """a mixed toward b by factor; a and b are sockets or constant colours/values."""
    node = tree.nodes.new("ShaderNodeMixRGB")
    node.blend_type = blend
    tree.links.new(factor, node.inputs["Fac"])
    for sock, v in ((node.inputs["Color1"], a), (node.inputs["Color2"], b)):
        if isinstance(v, bpy.types.NodeSocket):
            tree.links.new(v, sock)
        else:
            sock.default_value = tuple(v) + (1.0,) if len(v) == 3 else v
    return node.outputs["Color"]


def _math(tree, op, a, b):
    node = tree.nodes.new("ShaderNodeMath")
    node.operation = op
    for sock, v in zip(node.inputs, (a, b)):
        if isinstance(v, bpy.types.NodeSocket):
            tree.links.new(v, sock)
        else:
            sock.default_value = v
    return node.outputs["Value"]


def shade_skin(mat):
    """Give `mat` (the skin's material) the mask shader."""
    mat.use_nodes = True
    tree = mat.node_tree
    tree.nodes.clear()
    attr = tree.nodes.new("ShaderNodeAttribute")
    attr.attribute_name = COLOR_ATTRIBUTE
    split = tree.nodes.new("ShaderNodeSeparateColor")
    tree.links.new(attr.outputs["Color"], split.inputs["Color"])
    channel = dict(zip(MASKS, split.outputs))
    mask = {m: _step(tree, channel[m], -SOFTNESS[m] / 2, SOFTNESS[m] / 2) for m in MASKS}
    near, far = BORDER
    border = _math(tree, "SUBTRACT", _step(tree, channel["lips"], -far, -near),
                   _step(tree, channel["lips"], -near, 0.0))
    skin = COLORS["skin"]
    color = _mix(tree, _math(tree, "MULTIPLY", border, BORDER_WEIGHT), skin,
                 tuple(min(1.0, c * BORDER_LIGHTEN) for c in skin))
    rough = tree.nodes.new("ShaderNodeValue").outputs[0]
    rough.default_value = ROUGHNESS["skin"]
    for m in MASKS:
        color = _mix(tree, mask[m], color, COLORS[m])
        r = tree.nodes.new("ShaderNodeMapRange")  # roughness from skin's toward the mask's
        tree.links.new(mask[m], r.inputs["Value"])
        tree.links.new(rough, r.inputs["To Min"])
        r.inputs["To Max"].default_value = ROUGHNESS[m]
        rough = r.outputs["Result"]
    bsdf = tree.nodes.new("ShaderNodeBsdfPrincipled")
    tree.links.new(color, bsdf.inputs["Base Color"])
    tree.links.new(rough, bsdf.inputs["Roughness"])
    if "Specular" in bsdf.inputs:  # "Specular IOR Level" from 4.0, where the default is fine
        bsdf.inputs["Specular"].default_value = 0.35
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    tree.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    mat.diffuse_color = tuple(skin) + (1.0,)


def has_masks(obj):
    return obj.type == "MESH" and COLOR_ATTRIBUTE in obj.data.attributes
