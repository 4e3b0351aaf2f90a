"""``fix ID group massflow/mesh mesh MESH vec_side vx vy vz [count once|multiple]
[point_at_outlet px py pz [inside_out]] [file F | append F] [writeTime] [screen yes|no]
[delete_atoms yes|no]`` (LIGGGHTS ``fix_massflow_mesh.cpp``): the mass and number of the group's
particles that cross a mesh/surface from its inner side to its outer side.

Outer side: with ``vec_side`` (the mesh must be planar) the side of the plane ``vec_side``
points to; with ``point_at_outlet`` the side of the surface where the point is (``inside_out``
flips it), judged for particles touching the surface. A particle's side is kept per particle
(a per-atom field, so it follows sorting and restarts) while it is near the mesh, and forgotten
when it leaves (a particle that went round the mesh starts afresh). A move to the outer side
counts where the particle went through a triangle: with ``vec_side`` the point where its path
of the step meets the plane must lie on one, with ``point_at_outlet`` its nearest point of the
surface must not lie on the surface's rim (an edge of one triangle only). ``count multiple``
(the LIGGGHTS default) counts every such crossing, ``count once`` the first of each particle.
The count is made in ``pre_exchange``, after the drift, where LIGGGHTS's ``post_integrate``
makes it.

``f_ID[1..6]``: total mass crossed, particle count, mass flow rate and particle rate (since the
previous output that read them, over the simulated time since then, as LIGGGHTS), mass and
count deleted: with ``delete_atoms yes`` a particle that crossed is removed at once
(``Simulation.delete_particles``, ids kept as LIGGGHTS does: an outlet of a hopper).
Units: mass, particles, mass/time, 1/time.
"""
from __future__ import annotations

import io
import weakref

import numpy as np
from numba import njit

from ..contact.triangle_geometry import closest_on_triangle
from ..core.errors import InputError
from ..integrate.fixes import Fix

UNKNOWN, INNER, OUTER, COUNTED = 0, 1, 2, 3      # per-particle side marker


@njit(cache=True)
def _on_triangles(points, vertices, tol):
    """Whether each point lies on (within ``tol`` of) some triangle."""
    out = np.zeros(points.shape[0], dtype=np.bool_)
    for k in range(points.shape[0]):
        px, py, pz = points[k, 0], points[k, 1], points[k, 2]
        for t in range(vertices.shape[0]):
            qx, qy, qz, _ = closest_on_triangle(px, py, pz, vertices[t])
            if (px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2 <= tol * tol:
                out[k] = True
                break
    return out


@njit(cache=True)
def _nearest_on_mesh(points, vertices, closest, feature):
    """Nearest point of the mesh to each point and its feature (0 face, 1 edge, 2 vertex)."""
    for k in range(points.shape[0]):
        px, py, pz = points[k, 0], points[k, 1], points[k, 2]
        best = np.inf
        for t in range(vertices.shape[0]):
            qx, qy, qz, f = closest_on_triangle(px, py, pz, vertices[t])
            d2 = (px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2
            if d2 < best:
                best = d2
                closest[k, 0], closest[k, 1], closest[k, 2] = qx, qy, qz
                feature[k] = f


def boundary_edges(vertices: np.ndarray) -> np.ndarray:
    """(m, 2, 3) edges used by one triangle only (the mesh's rim); corners matched by rounded
    coordinates."""
    scale = float(np.ptp(vertices.reshape(-1, 3), axis=0).max()) or 1.0
    keys = np.round(vertices.reshape(-1, 3) / (1e-9 * scale)).astype(np.int64)
    _, vid = np.unique(keys, axis=0, return_inverse=True)
    vid = vid.reshape(-1, 3)
    pairs = np.concatenate([vid[:, [0, 1]], vid[:, [1, 2]], vid[:, [2, 0]]])
    ends = np.concatenate([vertices[:, [0, 1]], vertices[:, [1, 2]], vertices[:, [2, 0]]])
    _, inv, count = np.unique(np.sort(pairs, axis=1), axis=0, return_inverse=True,
                              return_counts=True)
    return ends[count[inv.ravel()] == 1]


def on_edges(p: np.ndarray, edges: np.ndarray, tol: float) -> np.ndarray:
    """Whether each point lies within ``tol`` of one of the edges."""
    out = np.zeros(p.shape[0], dtype=bool)
    if edges.shape[0] == 0:
        return out
    a, ab = edges[:, 0], edges[:, 1] - edges[:, 0]
    for s in range(0, p.shape[0], 1024):          # chunks bound the (points x edges) temporary
        q = p[s:s + 1024, None, :] - a[None]
        t = np.clip(np.einsum("pek,ek->pe", q, ab) / np.einsum("ek,ek->e", ab, ab), 0, 1)
        d = q - t[..., None] * ab[None]
        out[s:s + 1024] = np.einsum("pek,pek->pe", d, d).min(axis=1) <= tol * tol
    return out


def planar_normal(vertices: np.ndarray, normals: np.ndarray) -> np.ndarray | None:
    """The mesh's unit normal (of its first triangle) if it is planar, else None."""
    n0 = normals[0]
    size = float(np.ptp(vertices.reshape(-1, 3), axis=0).max()) or 1.0
    offset = (vertices.reshape(-1, 3) - vertices[0, 0]) @ n0
    if np.all(np.abs(np.abs(normals @ n0) - 1.0) < 1e-6) and np.all(np.abs(offset) < 1e-9 * size):
        return n0
    return None


class MassflowMesh(Fix):
    """See the module docstring. ``mesh_fix``: the MeshSurface fix whose triangles count."""
    reduction = "sum"

    def __init__(self, id: str, mesh_fix, group: str = "all", *, vec_side=None,
                 once: bool = False, point_at_outlet=None, inside_out: bool = False,
                 file: str | None = None, append: bool = False, write_time: bool = False,
                 screen: bool = False, delete_atoms: bool = False):
        super().__init__(id, group)
        if vec_side is None and point_at_outlet is None:
            raise InputError("massflow/mesh needs 'vec_side vx vy vz' or 'point_at_outlet px py "
                             "pz'", token=id)
        if point_at_outlet is not None and not once:
            raise InputError("massflow/mesh: 'point_at_outlet' needs 'count once' (as LIGGGHTS)",
                             token="point_at_outlet")
        if inside_out and point_at_outlet is None:
            raise InputError("massflow/mesh: 'inside_out' has a meaning only with "
                             "'point_at_outlet'", token="inside_out")
        self.mesh_id = mesh_fix.id
        self._mesh = mesh_fix.mesh
        self.vec_side = None if vec_side is None else [float(c) for c in vec_side]
        if self.vec_side is not None and not np.linalg.norm(self.vec_side) > 0:
            raise InputError("massflow/mesh: vec_side must be a nonzero vector",
                             token=str(vec_side[-1]))
        self.point_at_outlet = (None if point_at_outlet is None
                                else [float(c) for c in point_at_outlet])
        self.once = bool(once)
        self.inside_out = bool(inside_out)
        self.file = file
        self.append = bool(append)
        self.write_time = bool(write_time)
        self.screen = bool(screen)
        self.delete_atoms = bool(delete_atoms)
        if self.point_at_outlet is None:
            self._normal(check=True)
        self._side = f"massflow_{id}"          # per-atom marker (UNKNOWN ...), as LIGGGHTS
        self._xprev = f"massflow_{id}_x"       # position at the previous step, near the mesh
        self._mass = 0.0
        self._count = 0
        self._t_count = 0.0                    # time since the last output read the rates
        self._mass_last = 0.0
        self._count_last = 0
        self._mass_deleted = 0.0
        self._count_deleted = 0
        self._rates = (None, 0.0, 0.0)         # (step, mass rate, count rate) of that output
        self._appender = None
        self._finalizer = None
        self._geometry = (None, None)          # (mesh version, (lo, hi, size, normal))
        self._rim_of = (None, None)            # (mesh version, boundary edges)

    # -- set-up --------------------------------------------------------------------------
    def _normal(self, check: bool = False) -> np.ndarray:
        m = self._mesh
        n = planar_normal(m.vertices, m.normals)
        if n is None:
            raise InputError(f"massflow/mesh {self.id}: mesh {self.mesh_id} is not planar; "
                             "vec_side needs a planar mesh (use point_at_outlet)",
                             token=self.mesh_id)
        side = np.asarray(self.vec_side) / np.linalg.norm(self.vec_side)
        dot = float(n @ side)
        if check and abs(dot) < 1e-6:
            raise InputError(f"massflow/mesh {self.id}: vec_side lies in the mesh plane",
                             token=" ".join(f"{c:g}" for c in self.vec_side))
        return n if dot >= 0 else -n

    def setup(self, sim) -> None:
        s = sim.state
        if not s.has_field(self._side):
            s.add_field(self._side, (), np.int8)
            s.add_field(self._xprev, (3,), np.float64)
        if self.point_at_outlet is None:
            self._normal(check=True)

    def remove(self, sim) -> None:
        self._publish(sim)
        if self._finalizer is not None:
            self._finalizer.detach()
        for name in (self._side, self._xprev):
            sim.state.remove_field(name)

    def end_of_run(self, sim) -> None:
        self._publish(sim)

    # -- every step (after the drift, as LIGGGHTS's post_integrate) ---------------------
    def pre_exchange(self, sim) -> None:
        self._t_count += sim.dt
        s = sim.state
        if s.n == 0:
            return
        side = s.field(self._side)
        xprev = s.field(self._xprev)
        rows = sim.group_rows(self.group)
        v = self._mesh.vertices
        lo, hi, size, n = self._layout()
        margin = sim.neighbor.skin + float(s.radius[rows].max(initial=0.0))
        x = s.x[rows]
        near = np.all((x >= lo - margin) & (x <= hi + margin), axis=1)
        far = rows[~near]
        side[far[side[far] != COUNTED]] = UNKNOWN
        rows, x = rows[near], x[near]
        if rows.size == 0:
            return
        was = side[rows]
        if self.point_at_outlet is None:
            p0 = v[0, 0]
            outer = (x - p0) @ n > 0.0
            tracked = np.ones(rows.size, dtype=bool)
            moved = (was == INNER) & outer
            through = np.zeros(rows.size, dtype=bool)
            if moved.any():
                a, b = xprev[rows[moved]], x[moved]
                da, db = (a - p0) @ n, (b - p0) @ n
                # where the path of the step meets the plane (a moving mesh may leave da > 0)
                t = np.clip(np.divide(da, da - db, out=np.ones_like(da), where=da - db < 0.0),
                            0.0, 1.0)
                hit = a + t[:, None] * (b - a)
                through[moved] = _on_triangles(hit, v, 1e-9 * size)
        else:
            closest = np.empty_like(x)
            feature = np.empty(rows.size, dtype=np.int64)
            _nearest_on_mesh(np.ascontiguousarray(x), v, closest, feature)
            touching = np.einsum("ij,ij->i", x - closest, x - closest) < s.radius[rows] ** 2
            # nearest on an edge or corner: inside the surface unless that is on its rim
            tracked = touching.copy()
            rim = touching & (feature != 0)
            if rim.any():
                tracked[rim] = ~on_edges(closest[rim], self._rim(), 1e-9 * size)
            toward = np.einsum("ij,ij->i", x - closest, np.asarray(self.point_at_outlet) - closest)
            outer = (toward < 0.0) if self.inside_out else (toward > 0.0)
            through = (was == INNER) & outer & tracked
        crossed = through & (was != COUNTED)
        new = np.where(outer, OUTER, INNER).astype(np.int8)
        new[~tracked] = UNKNOWN
        if self.once:
            new[crossed] = COUNTED
        new[was == COUNTED] = COUNTED
        side[rows] = new
        xprev[rows] = x
        if crossed.any():
            hit_rows = rows[crossed]
            self._mass += float(s.mass[hit_rows].sum())
            self._count += int(hit_rows.size)
            self._report(sim, hit_rows)
            if self.delete_atoms:
                self._mass_deleted += float(s.mass[hit_rows].sum())
                self._count_deleted += sim.delete_particles(hit_rows, compress=False)

    def _rim(self) -> np.ndarray:
        m = self._mesh
        if self._rim_of[0] != m.version:
            self._rim_of = (m.version, boundary_edges(m.vertices))
        return self._rim_of[1]

    def _layout(self):
        """Bounding box, size and (vec_side) oriented normal of the mesh, per mesh version."""
        m = self._mesh
        version, layout = self._geometry
        if version != m.version:
            pts = m.vertices.reshape(-1, 3)
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            n = None if self.point_at_outlet is not None else self._normal()
            layout = (lo, hi, float((hi - lo).max()), n)
            self._geometry = (m.version, layout)
        return layout

    # -- output ---------------------------------------------------------------------------
    def _report(self, sim, rows) -> None:
        if self.file is None and not self.screen:
            return
        s = sim.state
        cg = sim.coarse_graining.factor
        cols = [s.id[rows].astype(np.float64)]
        if self.write_time:
            cols.append(np.full(rows.size, (sim.step + 1) * sim.dt))
        cols += [2.0 * s.radius[rows] / cg, *s.x[rows].T, *s.v[rows].T]
        buf = io.StringIO()
        np.savetxt(buf, np.column_stack(cols),
                   fmt=["%d"] + ["%.6g"] * (len(cols) - 1))
        text = buf.getvalue()
        if self.screen:
            sim.log(f"{self.id}: step {sim.step + 1}: crossed\n" + text.rstrip("\n"))
        if self.file is not None:
            self._open().write(text.encode())

    def _open(self):
        if self._appender is None:
            from ..io.atomic import AtomicAppender
            self._appender = AtomicAppender(self.file, keep_existing=self.append)
            self._finalizer = weakref.finalize(self, _publish_quietly, self._appender)
            if not self.append:
                head = "# ID" + (" time" if self.write_time else "") + " diameter x y z vx vy vz\n"
                self._appender.write(head.encode())
        return self._appender

    def _publish(self, sim) -> None:
        if self._appender is None:
            return
        from ..io.confine import write_error
        try:
            self._appender.publish()
        except OSError as exc:
            raise write_error(f"fix {self.id} massflow/mesh", self.file, sim.step, exc) from None

    def compute_vector(self, sim) -> np.ndarray:
        step, mass_rate, count_rate = self._rates
        if step != sim.step:
            # the rates since the previous output, as LIGGGHTS: every read at one step agrees
            dt = self._t_count
            mass_rate = (self._mass - self._mass_last) / dt if dt > 0 else 0.0
            count_rate = (self._count - self._count_last) / dt if dt > 0 else 0.0
            self._rates = (sim.step, mass_rate, count_rate)
            self._t_count = 0.0
            self._mass_last, self._count_last = self._mass, self._count
        return np.array([self._mass, float(self._count), mass_rate, count_rate,
                         self._mass_deleted, float(self._count_deleted)])

    @property
    def mass(self) -> float:
        return self._mass

    @property
    def count(self) -> int:
        return self._count

    # -- restarts ---------------------------------------------------------------------------
    def state_dict(self) -> dict:
        return {"mass": self._mass, "count": self._count, "t_count": self._t_count,
                "mass_last": self._mass_last, "count_last": self._count_last,
                "mass_deleted": self._mass_deleted, "count_deleted": self._count_deleted}

    def load_state(self, state: dict) -> None:
        self._mass = float(state["mass"])
        self._count = int(state["count"])
        self._t_count = float(state["t_count"])
        self._mass_last = float(state["mass_last"])
        self._count_last = int(state["count_last"])
        self._mass_deleted = float(state.get("mass_deleted", 0.0))
        self._count_deleted = int(state.get("count_deleted", 0))


def _publish_quietly(appender) -> None:
    try:
        appender.publish()
    except OSError:
        pass
