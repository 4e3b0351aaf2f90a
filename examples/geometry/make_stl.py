"""Write the STL meshes of the examples (ASCII, exact): ``python examples/geometry/make_stl.py``.

Geometry (SI units, metres), all from :mod:`jkrdem.walls.shapes`, normals pointing into the
region the particles fill (floor: up; insertion face: down, the direction particles leave it):

* ``drum/meshes/drum.stl`` — closed drum, radius 0.05, length 0.02, axis y through the origin
  (y from -0.01 to 0.01); 60 facets around (chord 5.2 mm, sagitta 68 µm), 4 along, caps of 2
  rings (840 triangles: a flat cap needs no fine tessellation, and a moving mesh costs time in
  proportion to its triangles).
* ``heap/meshes/floor.stl`` — floor 0.2 x 0.2 at z = 0, centred on the origin, 10 x 10 cells
  with alternating diagonals.
* ``heap/meshes/tube.stl`` — open tube, radius 0.02, z from 0 to 0.12, axis z; 48 around
  (chord 2.6 mm), 2 along (the tube is lifted: a moving mesh costs time per triangle).
* ``hopper/meshes/hopper.stl`` — cone frustum from r 0.012 at z 0.02 (the outlet, 24 mm across)
  to r 0.035 at z 0.06 (half-angle 30 degrees from the vertical), and a cylinder r 0.035 from
  z 0.06 to 0.11 on top; 48 around, the same corners on the seam ring so the two parts join
  without a crack.
* ``hopper/meshes/insertion_face.stl`` — a disc of radius 0.03 at z = 0.10 (inside the
  cylinder, 5 mm clear of its wall), normal -z.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from jkrdem.io.stl import normals_and_areas, write_stl
from jkrdem.walls import shapes

EXAMPLES = Path(__file__).resolve().parents[1]


def meshes() -> dict[str, np.ndarray]:
    """Relative path under examples/ -> triangles (ntri, 3, 3)."""
    return {
        "drum/meshes/drum.stl": shapes.drum(0.05, -0.01, 0.01, 60, 4, axis="y", n_radial=2),
        "heap/meshes/floor.stl": shapes.rectangle((-0.1, -0.1, 0.0), (0.2, 0.0, 0.0),
                                                  (0.0, 0.2, 0.0), 10, 10, alternate=True),
        "heap/meshes/tube.stl": shapes.cylinder(0.02, 0.0, 0.12, 48, 2),
        "hopper/meshes/hopper.stl": np.concatenate([
            shapes.cone_frustum(0.012, 0.035, 0.02, 0.06, 48, 4),
            shapes.cylinder(0.035, 0.06, 0.11, 48, 2)]),
        "hopper/meshes/insertion_face.stl": shapes.flip(shapes.disc(0.03, 0.10, 24, 3)),
    }


def main(root: Path = EXAMPLES) -> None:
    for rel, tri in meshes().items():
        path = root / rel
        write_stl(path, tri, name=path.stem)
        lo, hi = tri.reshape(-1, 3).min(axis=0), tri.reshape(-1, 3).max(axis=0)
        area = normals_and_areas(tri)[1].sum()
        print(f"{rel}: {len(tri)} triangles, area {area:.6g} m², "
              f"bounds {np.round(lo, 6).tolist()} .. {np.round(hi, 6).tolist()}")


if __name__ == "__main__":
    main()
