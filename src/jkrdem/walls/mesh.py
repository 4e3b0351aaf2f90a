"""Triangle meshes (``fix ID all mesh/surface file F.stl type T ...``) and their motion state.

A :class:`TriangleMesh` is geometry plus the velocity field of its surface, which is affine:
v(p) = A + W × p, the sum of the mesh's prescribed motions (``fix move/mesh``) and its conveyor
velocities (``surface_vel``, ``surface_ang_vel``), which move the surface without moving the
geometry. The mesh is a fix only so that scripts can name it; it applies no forces itself:
``fix wall/gran ... mesh`` (mesh_wall.py) does.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..core.errors import InputError
from ..integrate.fixes import Fix


def _floats3(a) -> list[float]:
    return a.tolist() if type(a) is np.ndarray else [float(x) for x in a]


def _cross3(a, b) -> tuple[float, float, float]:
    """3-vector cross product in Python floats (np.cross costs ~10 µs per call, and numpy
    scalar arithmetic several µs; this is called every step)."""
    a0, a1, a2 = _floats3(a)
    b0, b1, b2 = _floats3(b)
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(cache=True)
def _triangle_geometry(v, t, areas, normals, centroids):
    """Area, unit normal (v1 − v0) × (v2 − v0) and centroid of triangle ``t``."""
    ax, ay, az = v[t, 1, 0] - v[t, 0, 0], v[t, 1, 1] - v[t, 0, 1], v[t, 1, 2] - v[t, 0, 2]
    bx, by, bz = v[t, 2, 0] - v[t, 0, 0], v[t, 2, 1] - v[t, 0, 1], v[t, 2, 2] - v[t, 0, 2]
    cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    double_area = math.sqrt(cx * cx + cy * cy + cz * cz)
    areas[t] = 0.5 * double_area
    inv = 1.0 / max(double_area, 1e-300)
    normals[t, 0], normals[t, 1], normals[t, 2] = cx * inv, cy * inv, cz * inv
    for d in range(3):
        centroids[t, d] = (v[t, 0, d] + v[t, 1, d] + v[t, 2, d]) / 3.0


@njit(cache=True)
def _geometry(v, areas, normals, centroids):
    """Area, unit normal and centroid of every triangle (compiled rather than a chain of numpy
    temporaries)."""
    for t in range(v.shape[0]):
        _triangle_geometry(v, t, areas, normals, centroids)


# prescribed motions, as rows of the table ``_move`` reads (motion.py fills them)
LINEAR, ROTATE, WIGGLE = 0, 1, 2
MOTION_ROW = 12     # linear: v dt (3); rotate: R row-major (9), origin (3); wiggle: A (3), ω


@njit(cache=True)
def _move(v, kinds, table, t0, dt, areas, normals, centroids):
    """One step of a mesh's prescribed motions, in the order of the table's rows, then its
    geometry, in one pass over the triangles and in place.

    linear: x += v dt; rotate: x = R (x − o) + o with R the rotation by ω dt; wiggle:
    x += A (sin ω (t0 + dt) − sin ω t0), t0 the motion's time before the step."""
    nm = kinds.shape[0]
    shift = np.zeros((nm, 3))
    for k in range(nm):
        if kinds[k] == LINEAR:
            for d in range(3):
                shift[k, d] = table[k, d]
        elif kinds[k] == WIGGLE:
            w = table[k, 3]
            s = math.sin(w * (t0[k] + dt)) - math.sin(w * t0[k])
            for d in range(3):
                shift[k, d] = table[k, d] * s
    for t in range(v.shape[0]):
        for c in range(3):
            x, y, z = v[t, c, 0], v[t, c, 1], v[t, c, 2]
            for k in range(nm):
                if kinds[k] == ROTATE:
                    dx, dy, dz = x - table[k, 9], y - table[k, 10], z - table[k, 11]
                    x = dx * table[k, 0] + dy * table[k, 1] + dz * table[k, 2] + table[k, 9]
                    y = dx * table[k, 3] + dy * table[k, 4] + dz * table[k, 5] + table[k, 10]
                    z = dx * table[k, 6] + dy * table[k, 7] + dz * table[k, 8] + table[k, 11]
                else:
                    x += shift[k, 0]
                    y += shift[k, 1]
                    z += shift[k, 2]
            v[t, c, 0], v[t, c, 1], v[t, c, 2] = x, y, z
        _triangle_geometry(v, t, areas, normals, centroids)


def rotation_matrix(axis, angle_rad: float) -> np.ndarray:
    """Right-handed rotation by ``angle_rad`` about ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=np.float64)
    norm = np.linalg.norm(a)
    if a.shape != (3,) or norm == 0.0:
        raise InputError(f"rotation axis must be a nonzero 3-vector, got {list(axis)}")
    a = a / norm
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + np.sin(angle_rad) * k + (1.0 - np.cos(angle_rad)) * (k @ k)


class TriangleMesh:
    """Triangles (ntri, 3, 3), their material type and the velocity field of the surface."""

    def __init__(self, vertices, material_type: int, name: str = "mesh"):
        v = np.ascontiguousarray(vertices, dtype=np.float64)
        if v.ndim != 3 or v.shape[1:] != (3, 3):
            raise InputError(f"mesh {name}: triangles must have shape (n, 3, 3), got {v.shape}")
        self.name = name
        self.vertices = v
        self.material_type = int(material_type)
        self.surface_velocity = np.zeros(3)        # conveyor: A part
        self.surface_omega = np.zeros(3)           # conveyor: W part
        self.surface_origin = np.zeros(3)
        self.motions: list = []                    # move/mesh fixes, in the order declared
        self._motion_key = None                    # (motions, dt) the table below is for
        self._motion_kinds = self._motion_table = self._motion_t0 = None
        self.areas = None                          # geometry arrays, made by update_geometry
        self.version = 0
        self.track_stress = False                  # mesh/surface/stress: per-triangle forces
        self.triangle_force = np.zeros((len(v), 3))   # force of the particles on each triangle
        self.triangle_torque = np.zeros((len(v), 3))  # their torque about reference_point
        self.reference_point = np.zeros(3)
        self.update_geometry()

    @property
    def ntri(self) -> int:
        return self.vertices.shape[0]

    def update_geometry(self) -> None:
        self.version += 1     # walls re-gather the triangles
        n = self.vertices.shape[0]
        if self.areas is None or self.areas.shape[0] != n:
            self.areas, self.normals, self.centroids = np.empty(n), np.empty((n, 3)), np.empty((n, 3))
        _geometry(self.vertices, self.areas, self.normals, self.centroids)

    def advance_motions(self, dt: float) -> None:
        """One step of all prescribed motions (``move/mesh``), applied in the order they were
        declared, and the new geometry: one compiled pass over the triangles, in place. The
        Python work here does not depend on the number of triangles."""
        motions = self.motions
        key = (tuple(motions), dt)   # the objects: an id could be reused
        if key != self._motion_key:     # motion parameters are fixed once declared
            self._motion_key = key
            self._motion_kinds = np.array([mo.kind for mo in motions], dtype=np.int64)
            self._motion_table = np.array([mo.table_row(dt) for mo in motions],
                                          dtype=np.float64).reshape(len(motions), MOTION_ROW)
            self._motion_t0 = np.zeros(len(motions))
        t0 = self._motion_t0
        for k, mo in enumerate(motions):
            t0[k] = mo._elapsed
            mo._elapsed = mo._elapsed + dt
        self.version += 1     # walls re-gather the triangles
        _move(self.vertices, self._motion_kinds, self._motion_table, t0, dt, self.areas,
              self.normals, self.centroids)

    # -- placement (mesh/surface keywords, applied in the order given, as LIGGGHTS) ------
    def scale(self, factor: float) -> None:
        if not (np.isfinite(factor) and factor > 0.0):
            # 0 collapses every triangle to a point (no normals), a negative factor turns the
            # mesh inside out
            raise InputError(f"mesh scale must be a positive finite number, got {factor!r}",
                             token=str(factor))
        self.vertices *= factor
        self.update_geometry()

    def move(self, offset) -> None:
        self.vertices += np.asarray(offset, dtype=np.float64)
        self.update_geometry()

    def rotate(self, axis, angle_deg: float, origin=(0.0, 0.0, 0.0)) -> None:
        rot = rotation_matrix(axis, np.deg2rad(angle_deg))
        o = np.asarray(origin, dtype=np.float64)
        self.vertices[...] = (self.vertices - o) @ rot.T + o
        self.update_geometry()

    # -- velocity field ------------------------------------------------------------------
    def velocity_field(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, W) with v(p) = A + W × p for every point p of the surface now."""
        f = self.field_values()
        return np.array(f[:3]), np.array(f[3:])

    def field_values(self) -> tuple[float, ...]:
        """(A, W) of :meth:`velocity_field` as six Python floats (cheap enough for every step):
        the conveyor velocities plus every prescribed motion's field, in declared order."""
        c = _cross3(self.surface_omega, self.surface_origin)
        v0, v1, v2 = _floats3(self.surface_velocity)
        a0, a1, a2 = v0 - c[0], v1 - c[1], v2 - c[2]
        w0, w1, w2 = _floats3(self.surface_omega)
        for motion in self.motions:
            b0, b1, b2, u0, u1, u2 = motion.field_values()
            a0, a1, a2 = a0 + b0, a1 + b1, a2 + b2
            w0, w1, w2 = w0 + u0, w1 + u1, w2 + u2
        return a0, a1, a2, w0, w1, w2

    def velocity_at(self, points) -> np.ndarray:
        A, W = self.velocity_field()
        return A + np.cross(W, np.asarray(points, dtype=np.float64))

    def cell_data(self) -> dict:
        """Per-triangle data for mesh dumps: geometry, and forces/stresses when tracked."""
        data = {"normal": self.normals, "area": self.areas,
                "velocity": self.velocity_at(self.centroids)}
        if self.track_stress:
            f = self.triangle_force
            fn = np.einsum("ij,ij->i", f, self.normals)
            area = np.maximum(self.areas, 1e-300)
            data["force"] = f
            data["pressure"] = fn / area
            data["shear_stress"] = np.linalg.norm(f - fn[:, None] * self.normals, axis=1) / area
        return data


class MeshSurface(Fix):
    """``fix ID group mesh/surface file F type T [scale s] [move dx dy dz] [rotate axis ax ay az
    angle θ] [surface_vel vx vy vz] [surface_ang_vel origin x y z axis ax ay az omega w]``.
    ``stress`` (``mesh/surface/stress``) makes walls record the force on every triangle, so
    the total force and torque (``f_ID[1..6]``) and per-triangle stresses are available."""
    reduction = "sum"

    def __init__(self, id: str, mesh: TriangleMesh, group: str = "all", *, stress: bool = False,
                 reference_point=(0.0, 0.0, 0.0)):
        super().__init__(id, group)
        self.mesh = mesh
        self.stress = bool(stress)
        mesh.track_stress = self.stress
        mesh.reference_point = np.asarray(reference_point, dtype=np.float64)

    def fingerprint(self) -> list:
        m = self.mesh
        return [type(self).__name__, [m.material_type, m.ntri, self.stress,
                                      m.surface_velocity.tolist(), m.surface_omega.tolist(),
                                      float(np.sum(m.vertices))]]

    def state_dict(self) -> dict:
        return {"vertices": self.mesh.vertices.copy(),
                "triangle_force": self.mesh.triangle_force.copy(),
                "triangle_torque": self.mesh.triangle_torque.copy()}

    def load_state(self, state: dict) -> None:
        v = np.asarray(state["vertices"])
        if v.shape != self.mesh.vertices.shape:
            raise InputError(f"mesh {self.id}: the restart file holds {v.shape[0]} triangles, the "
                             f"mesh file {self.mesh.ntri}", token=self.id)
        self.mesh.vertices[...] = v
        self.mesh.triangle_force[...] = state["triangle_force"]
        self.mesh.triangle_torque[...] = state["triangle_torque"]
        self.mesh.update_geometry()

    # total force and torque of the particles on the mesh: f_ID[1..3] force, [4..6] torque
    extensive = False

    def summed_arrays(self) -> list:
        m = self.mesh
        return [m.triangle_force, m.triangle_torque] if self.stress else []

    def compute_vector(self, sim) -> np.ndarray:
        if not self.stress:
            raise InputError(f"fix {self.id} is mesh/surface: use mesh/surface/stress for forces",
                             token=self.id)
        return np.concatenate([self.mesh.triangle_force.sum(axis=0),
                               self.mesh.triangle_torque.sum(axis=0)])
