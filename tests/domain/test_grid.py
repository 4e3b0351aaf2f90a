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


def test_the_rows_other_ranks_need_become_the_last_rows():
    """``Domain._border_rows_last``: the rows sent as ghosts end up as one block at the end
    (the drift of the others need not wait for their ghost forces), each target list still
    names the same particles, and rows move only to make the block."""
    from types import SimpleNamespace

    from jkrdem.core.state import ParticleState
    from jkrdem.domain.domain import Domain
    rng = np.random.default_rng(11)
    s = ParticleState()
    s.add(rng.random((30, 3)), radius=0.01, density=1.0)
    targets = [np.array([2, 5, 29]), np.zeros(0, dtype=np.int64), np.array([5, 17, 28])]
    sent_ids = [s.id[t].copy() for t in targets]
    fake = SimpleNamespace(border_start=None)
    moved = Domain._border_rows_last(fake, s, targets)
    assert fake.border_start == 25
    assert set(np.concatenate(moved)) == set(range(25, 30))
    for ids, rows in zip(sent_ids, moved):
        assert np.array_equal(s.id[rows], ids)
    # rows 28 and 29 were border rows already; 2, 5, 17 traded with 25, 26, 27
    assert list(s.id[[2, 5, 17]]) == [26, 27, 28] and list(s.id[28:]) == [29, 30]
    version = s.layout_version
    again = Domain._border_rows_last(fake, s, moved)
    assert s.layout_version == version and fake.border_start == 25
    assert all(np.array_equal(a, b) for a, b in zip(again, moved))
    Domain._border_rows_last(fake, s, [np.zeros(0, dtype=np.int64)] * 3)
    assert fake.border_start == 30     # none
