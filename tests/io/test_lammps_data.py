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


_GOOD = """LAMMPS data file

2 atoms
1 atom types
0 1 xlo xhi
0 1 ylo yhi
0 1 zlo zhi

Atoms # sphere

1 1 0.1 2500 0.2 0.2 0.2
2 1 0.1 2500 0.6 0.6 0.6
"""


@pytest.mark.parametrize("old, new, message", [
    ("2 1 0.1 2500 0.6 0.6 0.6", "2 1 0.1 25x00 0.6 0.6 0.6", r"bad\.data:12: '25x00' is not a number"),
    ("2 1 0.1 2500 0.6 0.6 0.6", "2 1 0.1 2500 0.6 0.6", r"bad\.data:12: row of 6 numbers, the section's rows have 7"),
    ("2 atoms", "two atoms", r"bad\.data:3: 'two' is not a number"),
    ("2 1 0.1 2500 0.6 0.6 0.6", "2 1 0.1 2500 nan 0.6 0.6", r"atom 2 holds a value that is not finite"),
    ("2 1 0.1 2500 0.6 0.6 0.6", "2 3 0.1 2500 0.6 0.6 0.6", r"atom 2 has a type outside 1\.\.1"),
    ("2 1 0.1 2500 0.6 0.6 0.6", "2 1 -0.1 2500 0.6 0.6 0.6", r"atom 2 has a diameter that is not positive"),
    ("2 1 0.1 2500 0.6 0.6 0.6", "2 1 0.1 0 0.6 0.6 0.6", r"atom 2 has a density that is not positive"),
    ("Atoms # sphere", "Atoms # granular", r"bad\.data:9: Atoms section style 'granular' is not supported"),
])
def test_malformed_rows_are_reported_at_their_line(tmp_path, old, new, message):
    """Each mistake in a data file is one InputError naming the file and line (or the atom),
    never numpy's ValueError, and no NaN, foreign type or non-positive size reaches a kernel."""
    assert old in _GOOD
    (tmp_path / "bad.data").write_text(_GOOD.replace(old, new))
    with pytest.raises(jkrdem.InputError, match=message):
        read_sphere_data(tmp_path / "bad.data")


def test_sections_found_only_at_line_starts(tmp_path):
    """A section keyword in a comment or the title is no header; a second Atoms section is
    refused; blanks before a keyword are allowed, as LAMMPS trims its lines."""
    text = _GOOD.replace("LAMMPS data file", "Atoms and Velocities, a title") \
        .replace("1 atom types", "1 atom types  # Velocities follow? no").replace(
            "Atoms # sphere", "  Atoms # sphere")
    (tmp_path / "a.data").write_text(text)
    d = read_sphere_data(tmp_path / "a.data")
    assert list(d.id) == [1, 2] and d.radius[0] == pytest.approx(0.05)
    (tmp_path / "b.data").write_text(_GOOD + "\nAtoms # sphere\n\n3 1 0.1 2500 0.1 0.1 0.1\n")
    with pytest.raises(jkrdem.InputError, match=r"b\.data:14: a second Atoms section"):
        read_sphere_data(tmp_path / "b.data")
    (tmp_path / "c.data").write_bytes(b"\xff\xfe\x00binary")
    with pytest.raises(jkrdem.InputError, match="not a text file"):
        read_sphere_data(tmp_path / "c.data")
