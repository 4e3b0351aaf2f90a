"""Carrying contact history into a new list: the id -> row table (``place``) and the keyed
binary search (``merge`` + ``restore``) put every row in the same entry with the same signs,
whatever order the particle rows come in."""
import numpy as np

from jkrdem.contact.history import ACTIVE, BOND, FLIP_ON_SWAP, HIST_LEN
from jkrdem.neighbor import carry
from jkrdem.neighbor.owned import lower_keeps_array


def _list(n, rng, pairs_per_row=4):
    """A half list over ``n`` rows: each row i lists a few j > i (CSR start, j)."""
    js = [np.unique(rng.integers(i + 1, n, size=pairs_per_row)) if i < n - 1 else np.zeros(0)
          for i in range(n)]
    start = np.concatenate([[0], np.cumsum([len(j) for j in js])]).astype(np.int64)
    return start, np.concatenate(js).astype(np.int32)


def _history(m, rng):
    hist = rng.normal(size=(m, HIST_LEN))
    hist[:, ACTIVE] = (rng.random(m) < 0.6).astype(float)
    hist[:, BOND] = 0.0
    return hist


def _relisted(ids, start, j, rng):
    """The same pairs over the rows shuffled, half of them stored the other way round."""
    n = ids.shape[0]
    perm = rng.permutation(n)
    new_row = np.empty(n, dtype=np.int64)
    new_row[perm] = np.arange(n)
    rows_i = np.repeat(np.arange(n), np.diff(start))
    a, b = new_row[rows_i], new_row[j]
    swap = rng.random(a.shape[0]) < 0.5
    a, b = np.where(swap, b, a), np.where(swap, a, b)
    order = np.lexsort((b, a))
    a, b = a[order], b[order]
    new_start = np.concatenate([[0], np.cumsum(np.bincount(a, minlength=n))]).astype(np.int64)
    return ids[perm], new_start, b.astype(np.int32)


def test_place_and_restore_agree_on_shuffled_rows():
    rng = np.random.default_rng(5)
    n = 400
    ids = rng.permutation(np.arange(1, 3 * n, 3))[:n].astype(np.int64)    # gaps: not 1..n
    start, j = _list(n, rng)
    hist = _history(int(start[-1]), rng)
    flip = FLIP_ON_SWAP[:HIST_LEN].copy()
    part = carry.collect_unsorted(start, j, ids, hist)
    new_ids, new_start, new_j = _relisted(ids, start, j, rng)

    keyed = np.zeros((int(new_start[-1]), HIST_LEN))
    keys, rows, low = carry.merge([part], new_ids, HIST_LEN)
    found_keyed = carry.restore(new_start, new_j, new_ids, keys, rows, low, flip, keyed)

    placed = np.zeros_like(keyed)
    lo, table, unique = carry.row_table(new_ids)
    assert unique and carry.ids_dense(new_ids)
    filled = np.zeros(placed.shape[0], dtype=np.bool_)
    expected, found = carry.place(new_start, new_j, new_ids, n, lo, table, *part, flip, placed,
                                  filled, False)
    active = int((hist[:, ACTIVE] != 0).sum())
    assert expected == found == found_keyed == active
    assert np.array_equal(placed, keyed)
    assert np.any(placed[:, flip] < 0) and np.any(~filled)   # some flipped, some left empty


def test_place_keeps_the_first_copy_and_skips_other_ranks_contacts():
    rng = np.random.default_rng(6)
    n = 50
    ids = np.arange(1, n + 1, dtype=np.int64)
    start, j = _list(n, rng)
    hist = _history(int(start[-1]), rng)
    hist[:, ACTIVE] = 1.0
    flip = FLIP_ON_SWAP[:HIST_LEN].copy()
    own = carry.collect_unsorted(start, j, ids, hist)
    other = (own[0], own[1] + 100.0, own[2])            # a second copy, another rank's
    lo, table, _ = carry.row_table(ids)
    out = np.zeros_like(hist)
    filled = np.zeros(hist.shape[0], dtype=np.bool_)
    e1, f1 = carry.place(start, j, ids, n, lo, table, *own, flip, out, filled, False)
    e2, f2 = carry.place(start, j, ids, n, lo, table, *other, flip, out, filled, False)
    assert (e1, f1, e2, f2) == (hist.shape[0], hist.shape[0], 0, 0)
    assert np.array_equal(out, hist)
    # with only the first 10 rows owned, a pair of two later rows is another rank's, and so
    # (with keeper_owned, over MPI) is one whose keeper is a later row
    rows_i = np.repeat(np.arange(n), np.diff(start))
    owned = 10
    low, high = np.minimum(rows_i, j), np.maximum(rows_i, j)      # rows: ids less one
    keeper = np.where(lower_keeps_array(low + 1, high + 1), low, high)
    assert 0 < int((keeper == low).sum()) < keeper.size           # both ends keep some
    for keeper_owned, mine in ((False, (rows_i < owned) | (j < owned)),
                               (True, keeper < owned)):
        out[:] = 0.0
        filled[:] = False
        expected, found = carry.place(start, j, ids, owned, lo, table, *own, flip, out, filled,
                                      keeper_owned)
        assert expected == found == int(mine.sum())
        assert np.all(out[~mine] == 0.0)


def test_a_repeated_id_or_a_wide_span_takes_the_keyed_way():
    assert not carry.row_table(np.array([4, 7, 4], dtype=np.int64))[2]
    assert not carry.ids_dense(np.array([1, 10 ** 9], dtype=np.int64))
    assert carry.ids_dense(np.arange(1, 1000, dtype=np.int64))
