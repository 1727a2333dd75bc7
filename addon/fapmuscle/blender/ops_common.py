"""What every FAP Muscle operator shares: the face object of the context, one place where
FapmuscleError becomes self.report, and a progress bar."""

import contextlib

from ..errors import FapmuscleError

OPTIONS = {"REGISTER", "UNDO"}


def face_object(context):
    obj = context.object
    return obj if obj is not None and obj.type == "MESH" else None


def poll_face(context):
    return face_object(context) is not None


def poll_rig(context):
    obj = face_object(context)
    return obj is not None and obj.fapmuscle.is_rig


@contextlib.contextmanager
def progress(context):
    """A progress callback f(0..1) on the window manager's progress bar."""
    wm = context.window_manager
    wm.progress_begin(0, 100)
    try:
        yield lambda f: wm.progress_update(int(100 * f))
    finally:
        wm.progress_end()


def run(op, fn, *args, **kwargs):
    """Call fn; a FapmuscleError (or a bad value from the core) becomes an error report and
    CANCELLED. Returns (status set, result)."""
    try:
        return {"FINISHED"}, fn(*args, **kwargs)
    except FapmuscleError as exc:
        op.report({"ERROR"}, str(exc))
    except (ValueError, RuntimeError) as exc:
        op.report({"ERROR"}, f"{type(exc).__name__}: {exc}")
    return {"CANCELLED"}, None
