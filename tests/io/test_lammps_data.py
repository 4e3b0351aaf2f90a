import numpy as np
import pytest

import jkrdem
from jkrdem.io.lammps_data import read_sphere_data, tile, write_sphere_data


def test_round_trip_and_tiling(tmp_path):
    rng = np.random.default_rng(0)
    n = 50
    from jkrdem.io.lammps_data import SphereData
    d = SphereData(1, np.zeros(3), np.array([1.0, 2.0, 3.0]), rng.permutation(n) + 1,
                   np.ones(n, np.int32), rng.uniform(0.01, 0.02, n), np.full(n, 2500.0),
                   rng.random((n, 3)) * [1, 2, 3], np.zeros((n, 3), np.int32),
                   rng.normal(size=(n, 3)), rng.normal(size=(n, 3)))
    write_sphere_data(tmp_path / "a.data", d)
    back = read_sphere_data(tmp_path / "a.data")
    order = np.argsort(d.id)
    assert np.array_equal(back.id, d.id[order])
    for name in ("x", "v", "omega", "radius", "density"):
        assert np.array_equal(getattr(back, name), getattr(d, name)[order]), name   # %.17g is exact
    t = tile(back, 3, 2)
    assert t.id.size == 6 * n and np.unique(t.id).size == 6 * n
    assert t.hi[0] == pytest.approx(3.0) and t.hi[1] == pytest.approx(4.0)
    assert np.all(t.x[:, :2] >= 0) and np.all(t.x[:, 0] < 3.0) and np.all(t.x[:, 1] < 4.0)


def test_bad_file_is_a_clear_error(tmp_path):
    with pytest.raises(jkrdem.InputError, match="cannot read data file"):
        read_sphere_data(tmp_path / "missing.data")
    (tmp_path / "bad.data").write_text("title\n\nnothing here\n")
    with pytest.raises(jkrdem.InputError, match="not a LAMMPS data file"):
        read_sphere_data(tmp_path / "bad.data")
