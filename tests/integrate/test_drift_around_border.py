"""Over MPI the drift of the rows no other rank holds as ghosts runs before their ghost forces
have come back (``NVESphere._drift_around_border``): the numbers must be those of adding the
forces first and drifting every row in one pass, bit for bit."""
from types import SimpleNamespace

import numpy as np
import pytest

from jkrdem.integrate import kernels
from jkrdem.integrate.fixes import NVESphere


class PendingForces:
    """A stand-in for ``Domain``: the forces on the rows from ``border_start`` on arrive when
    ``finish_reverse`` is called (and only then)."""

    def __init__(self, f, torque, border_start, df, dt):
        self.f, self.torque, self.border_start, self.df, self.dt = (f, torque, border_start,
                                                                     df, dt)
        self.reverse_pending = True

    def finish_reverse(self):
        self.f[self.border_start:] += self.df
        self.torque[self.border_start:] += 0.5 * self.df
        self.reverse_pending = False


def _args(state, kick, high):
    x, v, omega, f, torque, mass, radius, mask, x_ref = state
    lo, hi = np.full(3, -np.inf), np.full(3, high)
    box_lo, box_hi = x_ref.min(axis=0) - 1e-9, x_ref.max(axis=0) + 1e-9
    return (x, v, omega, f, torque, mass, radius, mask, 1, 1e-3, x_ref, 0.05 ** 2, True,
            lo, hi, box_lo, box_hi, kick, np.array([0.0, 0.0, -9.81]), 1 if kick else 0,
            np.zeros(7), 0, x.shape[0], False)


def _state(rng, n):
    x = rng.random((n, 3))
    x_ref = x - rng.normal(scale=0.01, size=(n, 3))
    return [x, rng.normal(size=(n, 3)), rng.normal(size=(n, 3)), rng.normal(size=(n, 3)),
            rng.normal(size=(n, 3)), rng.random(n) + 0.5, rng.random(n) * 0.1 + 0.05,
            np.ones(n, dtype=np.int32), x_ref]


@pytest.mark.parametrize("border", [30, 1, 49, 0, 50])     # 0: every row, 50: none
@pytest.mark.parametrize("kick", [False, True])
@pytest.mark.parametrize("high", [np.inf, 0.9])      # 0.9: some particle leaves a fixed box
def test_the_split_drift_is_the_drift_after_waiting(border, kick, high):
    rng = np.random.default_rng(7)
    n = 50
    state = _state(rng, n)
    df = rng.normal(size=(n - border, 3))
    first = [a.copy() for a in state]
    waited = PendingForces(first[3], first[4], border, df, 1e-3)
    waited.finish_reverse()
    args = _args(first, kick, high)
    moved, bad = kernels.initial_integrate_check(*args)
    stats = args[-4].copy()

    second = [a.copy() for a in state]
    domain = PendingForces(second[3], second[4], border, df, 1e-3)
    nve = NVESphere("nve")
    sim = SimpleNamespace(state=SimpleNamespace(n=n))
    split_args = _args(second, kick, high)
    moved2, bad2 = nve._drift_around_border(sim, split_args, domain)

    assert not domain.reverse_pending
    for a, b in zip(first, second):
        assert np.array_equal(a, b)
    assert np.array_equal(stats, split_args[-4])
    assert (bool(moved), int(bad)) == (bool(moved2), int(bad2))
    if high < 1.0:
        assert bad == 1         # the case is one where the state check fires
