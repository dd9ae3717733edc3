"""Newmark's time integration constants.

Newmark (1959) with parameters β and γ: for a step Δt,

    ẍ_{n+1} = a0 (x_{n+1} − x_n) − a2 ẋ_n − a3 ẍ_n
    ẋ_{n+1} = a1 (x_{n+1} − x_n) − a4 ẋ_n − a5 ẍ_n

with a0 = 1/(βΔt²), a1 = γ/(βΔt), a2 = 1/(βΔt), a3 = 1/(2β) − 1, a4 = γ/β − 1,
a5 = Δt (γ/(2β) − 1) (Bathe 1996, Table 9.3).  The default β = 1/4, γ = 1/2 (average
acceleration) is unconditionally stable, second-order accurate and free of numerical
damping, which is what the TVDUM paper (Li et al. 2018) and Zhou & Chen (2014) use.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from bridgevbi.errors import ScenarioError


@dataclass(frozen=True)
class NewmarkParameters:
    """β and γ of Newmark's method (defaults: average acceleration)."""

    beta: float = 0.25
    gamma: float = 0.5

    def __post_init__(self) -> None:
        if not (np.isfinite(self.beta) and self.beta > 0):
            raise ScenarioError("solver.newmark.beta", f"expected a positive number, got {self.beta}")
        if not (np.isfinite(self.gamma) and self.gamma >= 0.5):
            raise ScenarioError(
                "solver.newmark.gamma",
                f"expected a number >= 0.5 (no negative numerical damping), got {self.gamma}",
            )

    def constants(self, time_step: float) -> NDArray[np.float64]:
        """The array [a0, a1, a2, a3, a4, a5] for step ``time_step`` [s]."""
        b, g, dt = self.beta, self.gamma, float(time_step)
        return np.array(
            [
                1.0 / (b * dt * dt),
                g / (b * dt),
                1.0 / (b * dt),
                1.0 / (2.0 * b) - 1.0,
                g / b - 1.0,
                dt * (g / (2.0 * b) - 1.0),
            ]
        )
