"""``SampleStatus``: how the foot-trajectory SQP of one sample ended (``FootTrajectories.status``).

A ``str`` enum, so that it compares equal to the strings of ``FootTrajectories.status`` and numpy
compares arrays of them with it: ``(feet.status == SampleStatus.CONVERGED).mean(axis=1)``.
The codes of the ``foot_solver.sto`` table are the members' positions in this order.
"""

from __future__ import annotations

from enum import StrEnum

__all__ = ["SampleStatus"]


class SampleStatus(StrEnum):
    """The outcome of one sample's SQP for one foot (osc-opt's ``SampleStatus``)."""

    CONVERGED = "converged"
    """Stance: force and moment residuals below tolerance; swing: the step vanished, clear of the ground."""
    ITERATION_LIMIT = "iteration_limit"
    """``max_iterations`` reached first; the last iterate is kept."""
    INFEASIBLE = "infeasible"
    """Clarabel found the linearised QP infeasible; the last iterate is kept."""
    STALLED = "stalled"
    """The steps vanished with the residual above tolerance (the wrench cannot be matched there)."""
    SOLVER_FAILURE = "solver_failure"
    """Clarabel failed otherwise (numerical error, insufficient progress)."""
