"""A speech computation on a thread of its own, so that Blender's UI stays live while a long line
is synthesised or aligned (espeak-ng and pocketsphinx release the GIL while they work): it
reports how far it got, and a cancel takes effect at its next step."""

import threading


class Cancelled(Exception):
    """Raised inside the job at its first step after cancel()."""


class Job:
    def __init__(self, fn, *args):
        """fn(*args, step): step(fraction) records progress, and raises Cancelled once the job
        was cancelled."""
        self.fraction = 0.0
        self._cancel = threading.Event()
        self._result = self._error = None
        self._thread = threading.Thread(target=self._run, args=(fn, args), daemon=True)
        self._thread.start()

    def _step(self, fraction):
        if self._cancel.is_set():
            raise Cancelled()
        self.fraction = fraction

    def _run(self, fn, args):
        try:
            self._result = fn(*args, self._step)
        except BaseException as exc:  # noqa: BLE001  handed to the thread that asks: result()
            self._error = exc

    def cancel(self):
        self._cancel.set()

    @property
    def done(self):
        return not self._thread.is_alive()

    def wait(self, timeout=None):
        self._thread.join(timeout)
        return self.done

    def result(self):
        """What fn returned, or its exception raised here; only once done."""
        if self._error is not None:
            raise self._error
        return self._result
