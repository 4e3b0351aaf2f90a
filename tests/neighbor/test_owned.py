"""Which rank computes a pair across a subdomain boundary (neighbor/owned.py)."""
import numpy as np

from jkrdem.neighbor.owned import drop_ghost_pairs, lower_keeps, lower_keeps_array


def test_the_keeper_is_the_top_bit_of_the_mixed_ids():
    # the hash written out with Python's integers, modulo 2**64
    rng = np.random.default_rng(1)
    low = rng.integers(1, 2 ** 31, 2000)
    high = low + rng.integers(1, 2 ** 20, 2000)
    mask = (1 << 64) - 1
    expected = [((int(a) * 0x9E3779B97F4A7C15 & mask) ^ (int(b) * 0xC2B2AE3D27D4EB4F & mask))
                >> 63 == 0 for a, b in zip(low, high)]
    assert np.array_equal(lower_keeps_array(low, high), expected)
    assert bool(lower_keeps(int(low[0]), int(high[0]))) == expected[0]


def test_pairs_across_a_boundary_split_about_evenly_whatever_the_numbering():
    # ids that follow space: a layer of a lattice against the next (a constant offset), and
    # neighbours along a row (consecutive ids), the cases where "the lower id" is one side
    layer = np.arange(1, 10001)
    for offset in (1, 2, 100, 101, 10000):
        share = lower_keeps_array(layer, layer + offset).mean()
        assert 0.45 < share < 0.55, (offset, share)   # 10,000 fair coins: sd 0.005


def test_each_pair_of_an_owned_and_a_ghost_is_kept_by_exactly_one_of_the_two_ranks():
    rng = np.random.default_rng(2)
    ids = rng.permutation(np.arange(1, 201))
    a_ids, b_ids = ids[:100], ids[100:]          # rank A owns 100, rank B the other 100
    pairs = [(int(x), int(y)) for x in a_ids[:30] for y in b_ids[:30]]

    def kept(own, ghost):
        # rows: owned then ghosts; every pair listed under its owned row
        rows = np.concatenate([own, ghost])
        row_of = {int(v): r for r, v in enumerate(rows)}
        counts = np.zeros(rows.size, dtype=np.int64)
        js = [[] for _ in rows]
        for x, y in pairs:
            i = row_of[x] if x in own else row_of[y]
            js[i].append(row_of[y] if x in own else row_of[x])
            counts[i] += 1
        start = np.concatenate([[0], np.cumsum(counts)])
        j = np.array([v for row in js for v in row], dtype=np.int32)
        s, jj, _ = drop_ghost_pairs(start, j, np.zeros(j.size, dtype=np.int8), own.size,
                                    rows)
        i_rows = np.repeat(np.arange(rows.size), np.diff(s))
        return {tuple(sorted((int(rows[i]), int(rows[k])))) for i, k in zip(i_rows, jj)}

    on_a, on_b = kept(a_ids, b_ids), kept(b_ids, a_ids)
    everyone = {tuple(sorted(p)) for p in pairs}
    assert on_a | on_b == everyone and not on_a & on_b
    assert 0.35 < len(on_a) / len(everyone) < 0.65
