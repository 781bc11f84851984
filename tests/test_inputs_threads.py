"""Fluid runs choose their NGSolve threads from the free cores (issue 13 item 6)."""

import pytest

from moorfsi.runs import threads as threads_module
from moorfsi.runs.threads import busy_cores, choose_threads


@pytest.fixture
def four_cores(monkeypatch):
    monkeypatch.setattr(threads_module, "allowed_cores", lambda: [0, 1, 2, 3])


@pytest.mark.parametrize("busy, expected", [(0.0, 4), (0.3, 4), (0.6, 3), (1.0, 3), (1.9, 2),
                                            (3.0, 1), (7.5, 1)])
def test_threads_are_the_free_cores(four_cores, busy, expected):
    threads, reason = choose_threads(measure=lambda cores: (busy, f"{busy} busy"))
    assert threads == expected
    assert f"{expected} thread" in reason and "4 cores" in reason and f"{busy} busy" in reason


def test_one_busy_core_of_two_gives_one_thread(monkeypatch):
    """The case of the issue: another process on one of two cores."""
    monkeypatch.setattr(threads_module, "allowed_cores", lambda: [0, 1])
    assert choose_threads(measure=lambda cores: (1.0, "one busy"))[0] == 1
    assert choose_threads(measure=lambda cores: (0.05, "idle"))[0] == 2


def test_the_case_and_mpi_decide_first(four_cores):
    never = lambda cores: pytest.fail("measured although the thread count was given")  # noqa: E731
    assert choose_threads(3, measure=never) == (3, "3 threads ([fluid] threads)")
    assert choose_threads(None, mpi_processes=4, measure=never)[0] == 1


def test_busy_cores_measures_this_machine():
    busy, how = busy_cores(sample_s=0.05)
    assert 0.0 <= busy <= len(threads_module.allowed_cores()) + 1e-9
    assert how
