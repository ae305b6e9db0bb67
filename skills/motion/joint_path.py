"""A geometric joint path q(s), s in [0, 1]: the natural cubic spline through joint waypoints."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt


class CubicJointPath:
    """The natural cubic spline through joint waypoints: twice continuously differentiable, with
    zero curvature at both ends.

    Example:

    .. code-block:: python

        path = CubicJointPath(np.linspace(0.0, 1.0, 21), waypoints)   # waypoints (21, dof)
        q, dq, ddq, dddq = path.evaluate(np.linspace(0.0, 1.0, 200))  # each (200, dof)
        path.q_start, path.q_end

    Args:
        s: Strictly increasing path parameters of the waypoints, from 0 to 1.
        waypoints: Joint positions at ``s``, shape (len(s), dof).
    """

    def __init__(self, s: npt.ArrayLike, waypoints: npt.ArrayLike):
        knots = np.asarray(s, dtype=float)
        y = np.asarray(waypoints, dtype=float)
        if knots.ndim != 1 or len(knots) < 2 or y.ndim != 2 or y.shape[0] != len(knots):
            raise ValueError(
                f"a path needs 2 or more knots and a waypoint row per knot, got {knots.shape} and {y.shape}"
            )
        if not np.all(np.isfinite(y)) or knots[0] != 0.0 or knots[-1] != 1.0 or np.any(np.diff(knots) <= 0):
            raise ValueError("knots must increase strictly from 0 to 1 and waypoints must be finite")
        self.knots = knots
        self.dof = y.shape[1]
        h = np.diff(knots)
        slope = np.diff(y, axis=0) / h[:, None]
        m = np.zeros_like(y)  # second derivatives at the knots; natural ends: m[0] = m[-1] = 0
        n = len(knots) - 1
        if n > 1:
            system = np.zeros((n - 1, n - 1))
            i = np.arange(n - 1)
            system[i, i] = 2.0 * (h[:-1] + h[1:])
            system[i[1:], i[:-1]] = h[1:-1]
            system[i[:-1], i[1:]] = h[1:-1]
            m[1:-1] = np.linalg.solve(system, 6.0 * np.diff(slope, axis=0))
        # q = a + b u + c u^2 + d u^3 on [s_k, s_k+1], u = s - s_k
        self._a = y[:-1]
        self._b = slope - h[:, None] * (2.0 * m[:-1] + m[1:]) / 6.0
        self._c = m[:-1] / 2.0
        self._d = np.diff(m, axis=0) / (6.0 * h[:, None])
        self.q_start = y[0].copy()
        self.q_end = y[-1].copy()

    def evaluate(self, s: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """q(s) and its first three derivatives with respect to s, each (len(s), dof)."""
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, 1.0)
        k = np.clip(np.searchsorted(self.knots, s, side="right") - 1, 0, len(self.knots) - 2)
        u = (s - self.knots[k])[:, None]
        a, b, c, d = self._a[k], self._b[k], self._c[k], self._d[k]
        q = a + u * (b + u * (c + u * d))
        dq = b + u * (2.0 * c + 3.0 * u * d)
        ddq = 2.0 * c + 6.0 * u * d
        return q, dq, ddq, 6.0 * d
