"""The processor grid: shapes, owners, ghost targets (no MPI needed)."""
import numpy as np
import pytest

from jkrdem.core.errors import InputError
from jkrdem.domain.grid import Grid, choose_shape


def test_shape_cuts_the_long_axis_first_and_keeps_given_counts():
    assert choose_shape(2, (4.0, 1.0, 1.0)) == (2, 1, 1)
    assert choose_shape(4, (1.0, 1.0, 4.0)) == (1, 1, 4)
    assert choose_shape(8, (1.0, 1.0, 1.0)) == (2, 2, 2)
    assert choose_shape(4, (1.0, 1.0, 1.0), (None, None, 1)) == (2, 2, 1)
    with pytest.raises(InputError, match="no grid of that shape has 4 ranks"):
        choose_shape(4, (1, 1, 1), (3, None, None))


def test_every_point_has_one_owner_and_its_brick_holds_it():
    g = Grid((2, 3, 1), (0, 0, 0), (1, 1, 1), (True, False, False))
    x = np.random.default_rng(0).uniform(-0.2, 1.2, (500, 3))
    owner = g.owner(x)
    assert owner.min() >= 0 and owner.max() < 6
    for r in range(6):
        lo, hi = g.brick(r)
        inside = x[owner == r]
        wrapped = inside.copy()
        wrapped[:, 0] -= np.floor(wrapped[:, 0])        # periodic x
        assert np.all((wrapped >= lo) & (wrapped <= hi))


def test_ghosts_go_to_the_bricks_within_the_cutoff_through_periodic_images():
    g = Grid((2, 1, 1), (0, 0, 0), (1, 1, 1), (True, True, True))
    x = np.array([[0.49, 0.5, 0.5],      # near the cut at 0.5: a ghost of rank 1
                  [0.01, 0.5, 0.5],      # near the periodic face: a ghost of rank 1 too
                  [0.25, 0.5, 0.5]])     # in the middle of rank 0's brick: none
    targets = g.ghost_targets(x, 0, 0.05)
    assert targets[0].size == 0
    assert targets[1].tolist() == [0, 1]
