"""build_rig: the Python-side checks in front of _core.FaceRig, with FapmuscleError messages.

Regions left out (None) are derived by the core from the feature points (face_landmarks /
region_labels in native/rig); the core raises ValueError naming the element for anything these
checks let through, which build_rig turns into a FapmuscleError too."""

import numpy as np

from ..errors import FapmuscleError
from ..parts.kinds import PART_NAMES
# The points FAPU is measured from (docs/ARCHITECTURE.md, fap/fapu.h).
FAPU_POINTS = ("3.1", "3.3", "3.5", "3.6", "9.15", "2.2", "8.3", "8.4")


def _vertices(v, what):
    a = np.asarray(v, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 3:
        raise FapmuscleError(f"{what}: expected an (n, 3) array of positions, got shape {a.shape}")
    bad = np.nonzero(~np.isfinite(a).all(axis=1))[0]
    if len(bad):
        raise FapmuscleError(f"{what}: vertex {bad[0]} is not finite ({a[bad[0]].tolist()})")
    return np.ascontiguousarray(a)


def _polygons(polys, n, what):
    """The polygons as int lists, checked by the core's one polygon check."""
    from ..core import _core

    try:
        out = _core.check_polygons([[int(x) for x in p] for p in polys], n, what)
    except ValueError as exc:
        raise FapmuscleError(str(exc)) from None
    if not out:
        raise FapmuscleError(f"{what}: no polygons")
    return out


def _points(points, n):
    """FDP id -> vertex index or (x, y, z); accepts the {"vertex", "co", "object"} form too."""
    out = {}
    for fdp, p in points.items():
        fdp = str(fdp)
        group, dot, idx = fdp.partition(".")
        if not dot or not group.isdigit() or not idx.isdigit() or not 2 <= int(group) <= 11:
            raise FapmuscleError(f"feature point {fdp!r}: not an FDP id like '2.1'")
        if isinstance(p, dict):
            vertex = p.get("vertex")
            if p.get("object", "skin") == "skin" and vertex is not None and int(vertex) >= 0:
                p = int(vertex)
            elif p.get("co") is not None:
                p = p["co"]
            else:
                raise FapmuscleError(f"feature point {fdp}: needs 'vertex' or 'co'")
        if isinstance(p, (int, np.integer)):
            if not 0 <= int(p) < n:
                raise FapmuscleError(f"feature point {fdp}: vertex {int(p)} is out of range "
                                     f"(the skin has {n} vertices)")
            out[fdp] = int(p)
        else:
            co = np.asarray(p, dtype=np.float64)
            if co.shape != (3,) or not np.isfinite(co).all():
                raise FapmuscleError(f"feature point {fdp}: {p!r} is neither a vertex index nor "
                                     "three finite coordinates")
            out[fdp] = tuple(float(c) for c in co)
    return out


def check_inputs(vertices, polygons, feature_points, regions=None, parts=None):
    """The checked, normalised arguments of _core.FaceRig; raises FapmuscleError."""
    from ..core import _core

    v = _vertices(vertices, "skin")
    polys = _polygons(polygons, len(v), "skin")
    points = _points(feature_points or {}, len(v))
    missing = [p for p in FAPU_POINTS if p not in points]
    if len(missing) == len(FAPU_POINTS):
        raise FapmuscleError("no FAPU feature points given (need e.g. " + ", ".join(FAPU_POINTS)
                             + "): detect or mark them first")
    reg = None
    if regions is not None:
        reg = np.asarray(regions)
        if reg.shape != (len(v),):
            raise FapmuscleError(f"regions: expected one id per skin vertex ({len(v)}), got "
                                 f"shape {reg.shape}")
        bad = np.nonzero((reg < 0) | (reg >= len(_core.REGIONS)))[0]
        if len(bad):
            raise FapmuscleError(f"regions: vertex {bad[0]} has id {reg[bad[0]]}, expected "
                                 f"0..{len(_core.REGIONS) - 1} ({', '.join(_core.REGIONS)})")
        reg = reg.astype(np.int32)
    ps = None
    if parts:
        ps = {}
        for name, part in parts.items():
            if name not in PART_NAMES:
                raise FapmuscleError(f"part {name!r}: unknown (parts: {', '.join(PART_NAMES)})")
            pv, pp = part
            pv = _vertices(pv, f"part {name}")
            ps[name] = (pv, _polygons(pp, len(pv), f"part {name}") if pp is not None and len(pp)
                        else [])
    return v, polys, points, reg, ps


def build_rig(vertices, polygons, feature_points, regions=None, parts=None, settings=None):
    """A _core.FaceRig (Blender axes). settings: RigSettings, a dict (RigSettings.to_dict form,
    partial is fine) or None. Bad input raises FapmuscleError naming the element."""
    from ..core import _core

    v, polys, points, reg, ps = check_inputs(vertices, polygons, feature_points, regions, parts)
    if isinstance(settings, dict):
        try:
            d = _core.RigSettings().to_dict()
            for key, value in settings.items():
                if isinstance(value, dict) and isinstance(d.get(key), dict):
                    for k2, v2 in value.items():
                        if isinstance(v2, dict) and isinstance(d[key].get(k2), dict):
                            d[key][k2].update(v2)
                        else:
                            d[key][k2] = v2
                else:
                    d[key] = value
            settings = _core.RigSettings.from_dict(d)
        except (ValueError, TypeError) as exc:
            raise FapmuscleError(f"rig settings: {exc}") from exc
    try:
        return _core.FaceRig(v, polys, points, regions=reg, parts=ps, settings=settings)
    except (ValueError, RuntimeError) as exc:
        raise FapmuscleError(f"the face could not be rigged: {exc}") from exc
