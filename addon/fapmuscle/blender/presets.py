"""Step 4: presets of the per-region settings (k_s, k_d, k_b, rest_scale, muscle_gain).
Built-in presets scale the core's defaults, or are fitted to captured shapes (FITTED: the
numbers in calibration/, written by the script that fits them); user presets are JSON files in
Blender's user presets folder (presets/fapmuscle/NAME.json: {region: {k_s: .., ...}})."""

import json
from pathlib import Path

import bpy
from bpy.props import EnumProperty, StringProperty

from ..core import _core
from ..errors import FapmuscleError
from . import ops_common, rig_store
from .properties import REGION_KEYS

ALL = "*"
# name -> (description, {region or ALL: {key: factor on the core's default}})
BUILT_IN = {
    "default": ("The core's defaults", {}),
    "soft": ("Soft, loose skin: weaker springs everywhere",
             {ALL: {"k_s": 0.5, "k_d": 0.5, "k_b": 0.5}}),
    "firm": ("Firm skin: stiffer springs everywhere", {ALL: {"k_s": 2.0, "k_d": 2.0, "k_b": 2.0}}),
    "expressive": ("Stronger muscles around the mouth, cheeks and brows",
                   {r: {"muscle_gain": 1.5} for r in ("lips", "cheeks", "brows", "forehead")}),
    "subtle": ("Weaker muscles everywhere", {ALL: {"muscle_gain": 0.6}}),
}
# name -> description; the values are calibration.fitted_presets.values(name)
FITTED = {
    "captured": "Fitted by Fit to Shapes, trade-offs allowed, on ICT-FaceKit's nine captured dev "
                "shapes: the mouth shapes and brows closer, jawOpen further",
}
BUILT_IN_NAMES = set(BUILT_IN) | set(FITTED)


def user_dir():
    return Path(bpy.utils.user_resource("SCRIPTS", path="presets")) / "fapmuscle"


def user_presets():
    d = user_dir()
    return sorted(p.stem for p in d.glob("*.json")) if d.is_dir() else []


def preset_values(name):
    """{region: {key: value}} for a built-in or user preset."""
    defaults = _core.RigSettings().to_dict().get("regions", {})
    if name in FITTED:
        from ..calibration import fitted_presets

        return fitted_presets.values(name)
    if name in BUILT_IN:
        factors = BUILT_IN[name][1]
        out = {}
        for region in _core.REGIONS:
            vals = dict(defaults.get(region, {}))
            for scope in (ALL, region):
                for k, f in factors.get(scope, {}).items():
                    vals[k] = vals.get(k, 1.0) * f
            out[region] = vals
        return out
    path = user_dir() / f"{name}.json"
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise FapmuscleError(f"preset {path}: cannot be read ({exc})") from exc
    if not isinstance(data, dict):
        raise FapmuscleError(f"preset {path}: expected {{region: {{k_s: ...}}}}")
    for region, vals in data.items():
        if region not in _core.REGIONS:
            raise FapmuscleError(f"preset {path}: unknown region {region!r}")
        bad = [k for k in vals if k not in REGION_KEYS]
        if bad:
            raise FapmuscleError(f"preset {path}: region {region}: unknown settings {bad}")
    return data


def apply_preset(obj, name):
    values = preset_values(name)
    rig = obj.fapmuscle
    if not rig.regions:
        rig_store.store_settings(obj, _core.RigSettings())
    for r in rig.regions:
        for k, v in values.get(r.name, {}).items():
            if k in REGION_KEYS:
                setattr(r, k, float(v))
    rig_store.touch(obj)


def save_preset(obj, name):
    name = name.strip()
    if not name or any(c in name for c in "/\\:") or name in BUILT_IN_NAMES:
        raise FapmuscleError(f"preset name {name!r}: use a plain name that is not built in")
    data = {r.name: {k: round(getattr(r, k), 6) for k in REGION_KEYS}
            for r in obj.fapmuscle.regions}
    if not data:
        raise FapmuscleError(f"'{obj.name}' has no region settings yet: build the rig first")
    path = user_dir() / f"{name}.json"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data, indent=1, sort_keys=True))
    except OSError as exc:
        raise FapmuscleError(f"preset {path}: cannot be written ({exc})") from exc
    return path


def _items(self, context):
    items = [(k, k.title(), v[0]) for k, v in BUILT_IN.items()]
    items += [(k, k.title(), v) for k, v in FITTED.items()]
    items += [(n, n, "Your preset") for n in user_presets()]
    _items.keep = items  # Blender needs the strings kept alive
    return items


class FAPMUSCLE_OT_apply_preset(bpy.types.Operator):
    """Set every region's spring constants, rest scale and muscle gain from a preset"""
    bl_idname = "fapmuscle.apply_preset"
    bl_label = "Apply Region Preset"
    bl_options = ops_common.OPTIONS
    bl_property = "preset"

    preset: EnumProperty(name="Preset", items=_items)

    @classmethod
    def poll(cls, context):
        return ops_common.poll_face(context)

    def execute(self, context):
        status, _ = ops_common.run(self, apply_preset, ops_common.face_object(context),
                                   self.preset)
        return status


class FAPMUSCLE_OT_save_preset(bpy.types.Operator):
    """Save the current region settings as a preset of your own"""
    bl_idname = "fapmuscle.save_preset"
    bl_label = "Save Region Preset"
    bl_options = ops_common.OPTIONS

    name: StringProperty(name="Name", default="my preset")

    @classmethod
    def poll(cls, context):
        obj = ops_common.face_object(context)
        return obj is not None and len(obj.fapmuscle.regions) > 0

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)

    def execute(self, context):
        status, path = ops_common.run(self, save_preset, ops_common.face_object(context),
                                      self.name)
        if path is not None:
            self.report({"INFO"}, f"preset saved to {path}")
        return status


CLASSES = (FAPMUSCLE_OT_apply_preset, FAPMUSCLE_OT_save_preset)
