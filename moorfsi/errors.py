"""The one error every integrator raises when a step fails.

``DivergenceError`` is a ``RuntimeError`` carrying the integrator's last good state (the
value its ``snapshot()`` returns, already restored on the integrator when the error is
raised) and a diagnosis: what failed, when, and what to try.  The run driver
(``moorfsi.runs``) catches it, writes that state as a checkpoint the user can inspect,
keeps every row written so far and stops with the diagnosis.
"""

from __future__ import annotations


class DivergenceError(RuntimeError):
    """A time step that failed (no convergence, a non-finite value, a step too small).

    ``state``: the last good state as ``snapshot()`` returns it (or None);
    ``time``: the simulated time (s) of that state; ``diagnosis``: a sentence for the user.
    """

    def __init__(self, message: str, state=None, time: float | None = None,
                 diagnosis: str = ""):
        super().__init__(message)
        self.state = state
        self.time = time
        self.diagnosis = diagnosis or message
