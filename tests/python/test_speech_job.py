"""A speech job on its own thread: its result, its error, and a cancel taking effect at its
next step."""
import threading

import pytest

from fapmuscle.errors import FapmuscleError
from fapmuscle.speech import job


def test_the_result_and_the_progress():
    j = job.Job(lambda x, step: (step(0.5), x * 2)[1], 21)
    assert j.wait(10) and j.result() == 42 and j.fraction == 0.5


def test_an_error_is_raised_where_the_result_is_asked_for():
    def fail(step):
        raise FapmuscleError("no voice 'xx'")
    j = job.Job(fail)
    assert j.wait(10)
    with pytest.raises(FapmuscleError, match="no voice"):
        j.result()


def test_cancel_stops_the_job_at_its_next_step():
    started, release, reached = threading.Event(), threading.Event(), []

    def work(step):
        started.set()
        release.wait(10)  # a long pass of the recogniser
        step(0.5)
        reached.append("after the step")
    j = job.Job(work)
    assert started.wait(10) and not j.done
    j.cancel()
    release.set()
    assert j.wait(10) and reached == []
    with pytest.raises(job.Cancelled):
        j.result()
