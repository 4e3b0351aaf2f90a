"""Mesh walls: ``fix ID group wall/gran model ... mesh n_meshes N meshes ID1 ... IDN``.

The meshes' triangles are one contact partner set for the composed kernel
(``_mesh_chunk``): R* = r_i, m* = m_i, the triangle's material type, and the wall velocity
at the contact point. Which triangles a particle may touch comes from a bin grid over the
triangles (neighbor/triangles.py), rebuilt with the particle neighbour list and whenever a mesh
has moved more than half the skin since the last build. Contact history lives in per-atom slots
(so it follows particle reordering and restarts).

Per step, the Python work does not depend on the number of triangles: the triangles, normals
and per-triangle velocity fields of all meshes live in persistent arrays (a single mesh's own
arrays, several meshes' gathered) updated in place by compiled loops when a mesh moved or its
velocity changed; the displacement since the candidate build is a compiled pass; the loads of
``mesh/surface/stress`` are a compiled scatter into persistent per-triangle arrays.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..contact import drivers, precompile
from ..contact.compose import compose_model
from ..contact.history import row_length
from ..contact.model import ContactModel
from ..contact.table import build_table, max_reach
from ..core.errors import InputError, unknown
from ..integrate.fixes import Fix
from ..neighbor.triangles import triangle_candidates
from .mesh import MeshSurface
from .primitive import wall_model

MAX_CONTACTS = 4     # contacts one particle can hold with one mesh wall (3 at a box corner)


class MeshWall(Fix):
    adds_force_only = True
    needs_absolute_displacement = True      # triangle candidates are built with the list

    def __init__(self, id: str, model: ContactModel | str, mesh_ids, group: str = "all"):
        super().__init__(id, group)
        self.model = wall_model(model, id)
        self.mesh_ids = list(mesh_ids)
        if not self.mesh_ids:
            raise InputError(f"fix {id}: a mesh wall needs at least one mesh", token=id)
        self.coef = None
        self._kernels = None
        self._chunk = None
        self._address = drivers.ChunkAddress()
        self._meshes = []
        self._built_for = None
        self._cand = None
        self._r_max_for = None
        self._force_tri = np.zeros((0, MAX_CONTACTS), dtype=np.int64)

    @property
    def wall_material_types(self) -> tuple[int, ...]:
        return tuple(sorted({m.material_type for m in self._meshes}))

    def _field(self, what: str) -> str:
        return f"meshwall:{self.id}:{what}"

    def setup(self, sim) -> None:
        self._meshes = []
        for mid in self.mesh_ids:
            fix = sim.fixes.get(mid)
            if not isinstance(fix, MeshSurface):
                meshes = [k for k, f in sim.fixes.items() if isinstance(f, MeshSurface)]
                raise unknown(f"mesh for wall {self.id}", mid, meshes)
            if not 1 <= fix.mesh.material_type <= sim.ntypes:
                raise InputError(f"mesh {mid}: material type {fix.mesh.material_type} is not one "
                                 f"of the box's types 1..{sim.ntypes}", token=mid)
            self._meshes.append(fix.mesh)
        self.coef = build_table(self.model, sim.materials, sim.ntypes)
        self._kernels = compose_model(self.model)
        s = sim.state
        width = row_length(self.model)      # only the columns this model's kernel uses
        for what, shape, dtype in (("tri", (MAX_CONTACTS,), np.int64),
                                   ("hist", (MAX_CONTACTS, width), np.float64),
                                   ("normal", (MAX_CONTACTS, 3), np.float64)):
            name = self._field(what)
            if s.has_field(name) and s.field(name).shape[1:] != shape:
                s.remove_field(name)
            if not s.has_field(name):
                s.add_field(name, shape, dtype)
        ms = self._meshes
        self._tri_type = np.concatenate([np.full(m.ntri, m.material_type, dtype=np.int64)
                                         for m in ms])
        ntri = self._tri_type.shape[0]
        self._offsets = np.cumsum([0] + [m.ntri for m in ms]).tolist()
        # persistent geometry: one mesh's own arrays, or all meshes' gathered (_geometry)
        self._tris = None if len(ms) == 1 else np.zeros((ntri, 3, 3))
        self._normals = None if len(ms) == 1 else np.zeros((ntri, 3))
        self._vel_a, self._vel_w = np.zeros((ntri, 3)), np.zeros((ntri, 3))
        self._seen_version = [None] * len(ms)      # mesh versions gathered
        self._seen_field = [None] * len(ms)        # mesh velocity fields filled in
        self._vertices_at_build = np.zeros((ntri, 3, 3))
        self._checked_versions = None              # mesh versions the displacement was taken at
        self._built_for = None
        self._r_max_for = None
        # mesh/surface/stress: per-triangle loads, scattered by a compiled loop
        self._track_stress = any(m.track_stress for m in ms)
        self._tri_mesh = np.repeat(np.arange(len(ms), dtype=np.int64), [m.ntri for m in ms])
        self._refs = np.array([m.reference_point for m in ms], dtype=np.float64).reshape(-1, 3)
        if len(ms) == 1:
            self._load_f, self._load_t = ms[0].triangle_force, ms[0].triangle_torque
        else:       # the stressed meshes' arrays become views of the gathered ones
            self._load_f, self._load_t = np.zeros((ntri, 3)), np.zeros((ntri, 3))
            for m, lo in zip(ms, self._offsets):
                if m.track_stress:
                    self._load_f[lo:lo + m.ntri] = m.triangle_force
                    self._load_t[lo:lo + m.ntri] = m.triangle_torque
                    m.triangle_force = self._load_f[lo:lo + m.ntri]
                    m.triangle_torque = self._load_t[lo:lo + m.ntri]

    def remove(self, sim) -> None:
        for what in ("tri", "hist", "normal"):
            sim.state.remove_field(self._field(what))

    def _geometry(self):
        """Triangles, normals and per-triangle velocity fields of all meshes: persistent arrays,
        updated in place (compiled) only for a mesh that moved or whose velocity changed."""
        ms = self._meshes
        if len(ms) == 1:
            tris, normals = ms[0].vertices, ms[0].normals
        else:
            tris, normals = self._tris, self._normals
        for i, m in enumerate(ms):
            lo = self._offsets[i]
            if len(ms) > 1 and m.version != self._seen_version[i]:
                self._seen_version[i] = m.version
                _copy_mesh(m.vertices, m.normals, tris, normals, lo)
            field = m.field_values()
            if field != self._seen_field[i]:
                self._seen_field[i] = field
                _fill_velocity(self._vel_a, self._vel_w, lo, self._offsets[i + 1],
                               np.array(field[:3]), np.array(field[3:]))
        return tris, normals, self._vel_a, self._vel_w

    def _reach(self, sim, key) -> float:
        if key != self._r_max_for:      # radii change only with the layout or a forced build
            self._r_max_for = key
            r_max = float(sim.state.radius.max()) if sim.state.n else 0.0
            self._reach_now = max_reach(self.model, self.coef, 2.0 * r_max)   # R* = r_i
        return self._reach_now

    def _candidates(self, sim, tris, reach, key):
        nl = sim.neighbor
        moved = False
        versions = [m.version for m in self._meshes]
        if self._built_for is not None and versions != self._checked_versions:
            # a mesh moved: more than skin/2 (any vertex, Euclidean) since the build?
            self._checked_versions = versions
            moved = _moved_beyond(tris, self._vertices_at_build, 0.5 * nl.skin)
        if key != self._built_for or moved:
            # right after a particle-list build particles stay within skin/2 of where they are
            # now; otherwise (first build, mesh moved) they may be skin/2 away already
            on_cycle = self._built_for is not None and key != self._built_for
            extra = reach + nl.skin * (1.0 if on_cycle else 2.0)
            self._cand = triangle_candidates(sim.state.x, sim.state.radius, tris, extra)
            self._built_for = key
            self._checked_versions = versions
            np.copyto(self._vertices_at_build, tris)
        return self._cand

    def precompile_requests(self, sim) -> list:
        """The kernel call of the coming steps (argument types only), for ``precompile``."""
        s = sim.state
        tris, normals, vel_a, vel_w = self._geometry()
        i8 = np.zeros(1, dtype=np.int64)
        rows = (np.zeros((0, MAX_CONTACTS), dtype=np.int64), np.zeros((0, MAX_CONTACTS, 3)))
        self._waited = False
        return [(self._kernels, "_mesh_chunk", drivers.mesh_chunk_args(
            s.x, s.v, s.omega, s.radius, s.mass, s.type, i8, i8, tris, normals, self._tri_type,
            vel_a, vel_w, 0.0, s.field(self._field("tri")), s.field(self._field("hist")),
            s.field(self._field("normal")), rows[0], rows[1], rows[1], self.coef, sim.dt, True,
            1, 1, s.f, s.torque))]

    def post_force(self, sim, update: bool) -> None:
        s = sim.state
        if s.n == 0:
            return
        if not getattr(self, "_waited", True):
            precompile.wait_for(self._kernels, "_mesh_chunk")
            self._waited = True
        tris, normals, vel_a, vel_w = self._geometry()
        key = (sim.neighbor.builds, s.layout_version)
        reach = self._reach(sim, key)
        start, cand = self._candidates(sim, tris, reach, key)
        n = s.n
        if self._force_tri.shape[0] != n:   # every row is rewritten by the kernel
            self._force_tri = np.zeros((n, MAX_CONTACTS), dtype=np.int64)
            self._force = np.zeros((n, MAX_CONTACTS, 3))
            self._point = np.zeros((n, MAX_CONTACTS, 3))
        threads = sim.threads_now
        nchunks = max(1, min(n, 4 * threads))
        args = (s.x, s.v, s.omega, s.radius, s.mass, s.type, start, cand, tris, normals,
                self._tri_type, vel_a, vel_w, reach, s.field(self._field("tri")),
                s.field(self._field("hist")), s.field(self._field("normal")), self._force_tri,
                self._force, self._point, self.coef, sim.dt, update, nchunks, threads, s.f,
                s.torque)
        if self._chunk is None or self._chunk[0] is not self._kernels or self._chunk[1] != key:
            # the chunk's address goes with the argument types it was compiled for, taken
            # again whenever the candidate and row arrays may have been made again
            self._chunk = (self._kernels, key, self._address.get(
                self._kernels._mesh_chunk, drivers.mesh_chunk_args(*args)))
        drivers.mesh_wall_forces(self._chunk[2], *args)
        if self._track_stress:
            # force of the particles on each triangle (minus the force on the particle) and its
            # torque about the mesh's reference point, from this step's contacts
            _scatter_loads(self._force_tri, self._force, self._point, self._tri_mesh, self._refs,
                           self._load_f, self._load_t)

    def contact_count(self, sim=None) -> int:
        """Particle–triangle contacts at the last force evaluation."""
        return int(np.count_nonzero(self._force_tri))


@njit(cache=True)
def _scatter_loads(force_tri, force, point, tri_mesh, refs, tri_force, tri_torque):
    """Serial scatter of the contact forces onto their triangles (few contacts, no races), into
    ``tri_force`` and ``tri_torque``, zeroed first."""
    tri_force[:] = 0.0
    tri_torque[:] = 0.0
    for i in range(force_tri.shape[0]):
        for s in range(force_tri.shape[1]):
            t = force_tri[i, s] - 1
            if t < 0:
                break      # slots are filled from the front
            r = tri_mesh[t]
            fx, fy, fz = -force[i, s, 0], -force[i, s, 1], -force[i, s, 2]
            ax = point[i, s, 0] - refs[r, 0]
            ay = point[i, s, 1] - refs[r, 1]
            az = point[i, s, 2] - refs[r, 2]
            tri_force[t, 0] += fx
            tri_force[t, 1] += fy
            tri_force[t, 2] += fz
            tri_torque[t, 0] += ay * fz - az * fy
            tri_torque[t, 1] += az * fx - ax * fz
            tri_torque[t, 2] += ax * fy - ay * fx


@njit(cache=True)
def _copy_mesh(vertices, normals, tris, tri_normals, lo):
    """One mesh's vertices and normals into the gathered arrays, from row ``lo``."""
    for t in range(vertices.shape[0]):
        for c in range(3):
            for d in range(3):
                tris[lo + t, c, d] = vertices[t, c, d]
        for d in range(3):
            tri_normals[lo + t, d] = normals[t, d]


@njit(cache=True)
def _fill_velocity(vel_a, vel_w, lo, hi, a, w):
    """Rows lo..hi-1 of the per-triangle velocity field v(p) = A + W × p."""
    for t in range(lo, hi):
        for d in range(3):
            vel_a[t, d] = a[d]
            vel_w[t, d] = w[d]


@njit(cache=True)
def _moved_beyond(tris, ref, limit):
    """Has any vertex moved farther than ``limit`` from ``ref``?"""
    lim2 = limit * limit
    for t in range(tris.shape[0]):
        for c in range(3):
            dx = tris[t, c, 0] - ref[t, c, 0]
            dy = tris[t, c, 1] - ref[t, c, 1]
            dz = tris[t, c, 2] - ref[t, c, 2]
            if dx * dx + dy * dy + dz * dz > lim2:
                return True
    return False
