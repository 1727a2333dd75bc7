"""Wires the stored rig's update callbacks (properties.ON_EDIT) to what an edit sets off: a rig
edit rebuilds and re-previews, a FAP or preview toggle re-previews, a part's new kind moves it to
its slot. The data layer (properties) stays free of the modules that act on it."""

from . import parts_store, preview, properties, rig_store

CLASSES = ()
REGISTER_ORDER = 65  # after the property groups (10) and the preview's handlers (60)
_UNWIRED = dict(properties.ON_EDIT)


def _rig_edited(obj):
    rig_store.touch(obj)
    preview.schedule(obj)


def register_extra():
    properties.ON_EDIT.update(rig=_rig_edited, faps=preview.on_faps_changed,
                              preview=preview.on_preview_toggled,
                              part_kind=parts_store.kind_changed)


def unregister_extra():
    properties.ON_EDIT.update(_UNWIRED)
