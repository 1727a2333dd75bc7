"""Long work in an operator's modal loop, shared by Bake, Fit to Shapes and the Speak operators:
a timer, the progress bar and the status bar while it runs, Esc to cancel, and the three always
released however the work ends."""

import time

from ..errors import FapmuscleError
from . import ops_common

SLICE_SECONDS = 0.05  # work per timer tick, so the UI stays responsive and Esc is seen
TICK_SECONDS = 0.01  # the timer that drives stepped work


class ModalWork:
    """Mixin for an Operator: begin_modal() starts the loop, end_modal() releases it, and
    step_modal() runs a generator of progress items a slice per tick."""

    def begin_modal(self, context, tick=TICK_SECONDS):
        wm = context.window_manager
        wm.progress_begin(0, 100)
        self._timer = wm.event_timer_add(tick, window=context.window)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def end_modal(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        context.workspace.status_text_set(None)

    def show_progress(self, context, fraction, text):
        context.window_manager.progress_update(int(100 * fraction))
        context.workspace.status_text_set(text)

    def step_modal(self, context, event, steps, show, finish, what):
        """One modal call over `steps` (a generator): Esc closes it; a timer tick runs it for a
        slice and calls show(context, item) with its last item; when it ends, finish(context)
        gives the result. `what` names the work in the reports ("bake", "fit")."""
        if event.type == "ESC":
            steps.close()
            self.end_modal(context)
            self.report({"WARNING"}, f"{what} cancelled: {self.UNCHANGED}")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        t_end = time.perf_counter() + SLICE_SECONDS
        try:
            while True:
                item = next(steps)
                if time.perf_counter() >= t_end:
                    break
            show(context, item)
        except StopIteration:
            self.end_modal(context)
            status, out = ops_common.run(self, finish, context)
            return out if out is not None else status
        except Exception as exc:  # noqa: BLE001  the timer and progress bar must not leak
            self.end_modal(context)
            self.report({"ERROR"}, f"{what} failed, {self.UNCHANGED}: {exc}")
            if not isinstance(exc, (FapmuscleError, ValueError, RuntimeError)):
                raise
            return {"CANCELLED"}
        return {"RUNNING_MODAL"}
