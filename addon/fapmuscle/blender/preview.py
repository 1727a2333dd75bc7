"""Live FAP preview: when a FAP slider changes (update callback) or the frame changes (animated
sliders fire no update callbacks), evaluate the native rig and write the "FAP Preview" shape key."""

import bpy

from ..errors import FapmuscleError
from . import rig_store

_busy = set()
_last_error = {}


def evaluate(obj):
    """Evaluate the rig at the object's current FAP values and write the preview keys."""
    rig = rig_store.face_rig(obj)
    faps, viseme, expression = rig_store.frame_values(obj)
    positions = rig.evaluate(faps, viseme, expression)
    rig_store.apply_positions(obj, positions)
    return positions


def update(obj):
    """evaluate() for a live-preview object; errors are printed once per message, not raised
    (this runs inside property callbacks and frame handlers)."""
    if not rig_store.is_rigged(obj) or not obj.fapmuscle.preview or obj.name_full in _busy:
        return False
    if obj.mode == "EDIT":  # Edit Mode holds its own copy of the shape keys
        _last_error[obj.name_full] = "leave Edit Mode to see the FAP preview"
        return False
    _busy.add(obj.name_full)
    try:
        evaluate(obj)
        _last_error.pop(obj.name_full, None)
        return True
    except (FapmuscleError, ValueError, RuntimeError) as exc:
        if _last_error.get(obj.name_full) != str(exc):
            _last_error[obj.name_full] = str(exc)
            print(f"fapmuscle preview of '{obj.name}': {exc}")
        return False
    finally:
        _busy.discard(obj.name_full)


def last_error(obj):
    return _last_error.get(obj.name_full)


_pending = set()
DELAY = 0.25  # seconds: a dragged region slider rebuilds the rig once it rests


def schedule(obj):
    """Re-evaluate `obj` shortly (the rig rebuilds after a settings change, ~0.3 s at 20k
    vertices: coalesce a slider drag into one rebuild)."""
    if bpy.app.background or not rig_store.is_rigged(obj) or not obj.fapmuscle.preview:
        return
    if not _pending:
        bpy.app.timers.register(_run_pending, first_interval=DELAY)
    _pending.add(obj.name_full)


def _run_pending():
    names = list(_pending)
    _pending.clear()
    for name in names:
        obj = bpy.data.objects.get(name)
        if obj is not None:
            update(obj)
    return None  # one-shot


def on_faps_changed(obj):
    update(obj)


def on_preview_toggled(obj):
    if obj.fapmuscle.preview:
        update(obj)


def _animated(obj):
    ad = obj.animation_data
    return ad is not None and (ad.action is not None or len(ad.drivers) or len(ad.nla_tracks))


@bpy.app.handlers.persistent
def _frame_changed(scene, depsgraph=None):
    for obj in scene.objects:
        if obj.type == "MESH" and obj.fapmuscle.is_rig and obj.fapmuscle.preview and _animated(obj):
            update(obj)


@bpy.app.handlers.persistent
def _file_loaded(*_):
    """A new file: its rigs rebuild from their stored data on first use."""
    rig_store._cache.clear()
    _last_error.clear()


CLASSES = ()
REGISTER_ORDER = 60
_HANDLERS = ((bpy.app.handlers.frame_change_post, _frame_changed),
             (bpy.app.handlers.load_post, _file_loaded))


def register_extra():
    for handlers, fn in _HANDLERS:
        if fn not in handlers:
            handlers.append(fn)


def unregister_extra():
    for handlers, fn in _HANDLERS:
        if fn in handlers:
            handlers.remove(fn)
