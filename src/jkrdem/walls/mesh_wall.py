"""Mesh walls: ``fix ID group wall/gran model ... mesh n_meshes N meshes ID1 ... IDN``.

The meshes' triangles are one contact partner set for the composed kernel
(``mesh_wall_forces``): R* = r_i, m* = m_i, the triangle's material type, and the wall velocity
at the contact point. Which triangles a particle may touch comes from a bin grid over the
triangles (neighbor/triangles.py), rebuilt with the particle neighbour list and whenever a mesh
has moved more than half the skin since the last build. Contact history lives in per-atom slots
(so it follows particle reordering and restarts).
"""
from __future__ import annotations

import numba
import numpy as np
from numba import njit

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

    def __init__(self, id: str, model: ContactModel | str, mesh_ids, group: str = "all"):
        super().__init__(id, group)
        self.model = wall_model(model, id)
        self.mesh_ids = list(mesh_ids)
        if not self.mesh_ids:
            raise InputError(f"fix {id}: a mesh wall needs at least one mesh", token=id)
        self.coef = None
        self._kernels = None
        self._meshes = []
        self._built_for = None
        self._vertices_at_build = None
        self._cand = None
        self._geometry_key = None
        self._gathered = None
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
        self._tri_type = np.concatenate([np.full(m.ntri, m.material_type, dtype=np.int64)
                                         for m in self._meshes])
        self._built_for = None
        self._geometry_key = None

    def remove(self, sim) -> None:
        for what in ("tri", "hist", "normal"):
            sim.state.remove_field(self._field(what))

    def _geometry(self):
        """Triangles, normals and per-triangle velocity fields of all meshes, gathered again
        only when a mesh moved or its velocity changed."""
        fields = [m.velocity_field() for m in self._meshes]
        key = (tuple(m.version for m in self._meshes),
               tuple(float(x) for a, w in fields for x in (*a, *w)))
        if key != self._geometry_key:
            self._geometry_key = key
            ms = self._meshes
            tris = ms[0].vertices if len(ms) == 1 else np.concatenate([m.vertices for m in ms])
            self._gathered = (
                np.ascontiguousarray(tris), np.concatenate([m.normals for m in ms]),
                np.concatenate([np.broadcast_to(a, (m.ntri, 3)) for m, (a, _) in zip(ms, fields)]),
                np.concatenate([np.broadcast_to(w, (m.ntri, 3)) for m, (_, w) in zip(ms, fields)]))
        return self._gathered

    def _reach(self, sim) -> float:
        r_max = float(sim.state.radius.max()) if sim.state.n else 0.0
        return max_reach(self.model, self.coef, 2.0 * r_max)   # R* = r_i against a wall

    def _candidates(self, sim, tris, reach):
        nl = sim.neighbor
        key = (nl.builds, sim.state.layout_version)
        moved = 0.0
        if self._vertices_at_build is not None and any(m.motions for m in self._meshes):
            moved = float(np.abs(tris - self._vertices_at_build).max())
        if key != self._built_for or moved > 0.5 * nl.skin:
            # right after a particle-list build particles stay within skin/2 of where they are
            # now; otherwise (first build, mesh moved) they may be skin/2 away already
            on_cycle = self._built_for is not None and key != self._built_for
            extra = reach + nl.skin * (1.0 if on_cycle else 2.0)
            self._cand = triangle_candidates(sim.state.x, sim.state.radius, tris, extra)
            self._built_for = key
            self._vertices_at_build = tris.copy()
        return self._cand

    def post_force(self, sim, update: bool) -> None:
        s = sim.state
        if s.n == 0:
            return
        tris, normals, vel_a, vel_w = self._geometry()
        reach = self._reach(sim)
        start, cand = self._candidates(sim, tris, reach)
        n = s.n
        if self._force_tri.shape[0] != n:   # every row is rewritten by the kernel
            self._force_tri = np.zeros((n, MAX_CONTACTS), dtype=np.int64)
            self._force = np.zeros((n, MAX_CONTACTS, 3))
            self._point = np.zeros((n, MAX_CONTACTS, 3))
        nchunks = max(1, min(n, 4 * numba.get_num_threads()))
        self._kernels.mesh_wall_forces(
            s.x, s.v, s.omega, s.radius, s.mass, s.type, start, cand, tris, normals,
            self._tri_type, vel_a, vel_w, reach, s.field(self._field("tri")),
            s.field(self._field("hist")), s.field(self._field("normal")), self._force_tri,
            self._force, self._point, self.coef, sim.dt, update, nchunks, s.f, s.torque)
        if any(m.track_stress for m in self._meshes):
            self._triangle_loads()

    def _triangle_loads(self) -> None:
        """Force of the particles on each triangle (minus the force on the particle) and its
        torque about the mesh's reference point, from this step's contacts."""
        ntri = self._tri_type.shape[0]
        refs = np.concatenate([np.broadcast_to(m.reference_point, (m.ntri, 3))
                               for m in self._meshes])
        force, torque = np.zeros((ntri, 3)), np.zeros((ntri, 3))
        _accumulate_loads(self._force_tri, self._force, self._point, refs, force, torque)
        offset = 0
        for m in self._meshes:
            if m.track_stress:
                m.triangle_force[:] = force[offset:offset + m.ntri]
                m.triangle_torque[:] = torque[offset:offset + m.ntri]
            offset += m.ntri

    def contact_count(self) -> int:
        """Particle–triangle contacts at the last force evaluation."""
        return int(np.count_nonzero(self._force_tri))


@njit(cache=True)
def _accumulate_loads(force_tri, force, point, refs, tri_force, tri_torque):
    """Serial scatter of the contact forces onto their triangles (few contacts, no races)."""
    for i in range(force_tri.shape[0]):
        for s in range(force_tri.shape[1]):
            t = force_tri[i, s] - 1
            if t < 0:
                break      # slots are filled from the front
            fx, fy, fz = -force[i, s, 0], -force[i, s, 1], -force[i, s, 2]
            ax = point[i, s, 0] - refs[t, 0]
            ay = point[i, s, 1] - refs[t, 1]
            az = point[i, s, 2] - refs[t, 2]
            tri_force[t, 0] += fx
            tri_force[t, 1] += fy
            tri_force[t, 2] += fz
            tri_torque[t, 0] += ay * fz - az * fy
            tri_torque[t, 1] += az * fx - ax * fz
            tri_torque[t, 2] += ax * fy - ay * fx
