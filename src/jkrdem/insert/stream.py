"""``fix ID group insert/stream seed S distributiontemplate D nparticles N | mass M
particlerate R | massrate R insertion_face MESH extrude_length L | insert_every n [duration d]
[vel constant vx vy vz] ...`` (LIGGGHTS ``fix_insert_stream.cpp``).

The face (a planar triangle mesh, ``sim.fixes[MESH].mesh.vertices``) is extruded opposite to
the insertion velocity v: its normal n is flipped so that v·n > 0, and particles are created in
the slab behind it, at depth r + u·L with the overlap check, r + u·(L − 2r) without (as
LIGGGHTS), at uniform
points of the face (with ``all_in yes`` at least r from the face's boundary edges). Give either
``extrude_length L`` — then insert_every = int(L / (|v·n|·Δt)), so each packet has moved on by
the slab depth when the next one comes — or ``insert_every n`` (L = duration·Δt·|v·n|, duration
defaulting to n; duration < n gives a pulsed stream), not both (as LIGGGHTS). L must be at
least 3 largest radii.

As in LIGGGHTS, a particle rides through the slab at the normal velocity (v·n)n, forces
ignored, until it reaches the face; there it is released with the insertion velocity v (and
``omega``), so the flow through the face has exactly the velocity and rate asked for. The
ride is per-atom state (``release:<ID>``: start position, insertion and release steps, riding
velocity), so it survives restarts and reorders.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from .geometry import PlanarFace, outside_box
from .rate import RateInsert

_TINY = 1e-14        # LIGGGHTS FIX_INSERT_STREAM_TINY: steps from lengths, round-off proof


def mesh_fixes(sim) -> list[str]:
    return [k for k, f in sim.fixes.items() if getattr(getattr(f, "mesh", None), "vertices",
                                                        None) is not None]


class InsertStream(RateInsert):
    STYLE = "insert/stream"

    def __init__(self, id: str, seed: int, distribution: str, insertion_face: str,
                 group: str = "all", *, extrude_length: float | None = None,
                 duration: int | None = None, **kw):
        super().__init__(id, seed, distribution, group, **kw)
        if (extrude_length is None) == (self.insert_every is None):
            both = extrude_length is not None
            raise InputError("insert/stream needs " + ("either 'extrude_length' or 'insert_every', "
                             "not both" if both else "'extrude_length' or 'insert_every'") +
                             " (as LIGGGHTS)", token="extrude_length" if both else None,
                             allowed=["extrude_length", "insert_every"], suggestion="")
        if extrude_length is not None and duration is not None:
            raise InputError("insert/stream: 'duration' goes with 'insert_every', not with "
                             "'extrude_length' (as LIGGGHTS)", token="duration")
        if extrude_length is not None and not extrude_length > 0:
            raise InputError(f"extrude_length must be positive, got {extrude_length:g}",
                             token=str(extrude_length))
        if duration is not None and not (1 <= int(duration) <= self.insert_every):
            raise InputError(f"duration must be in 1..insert_every ({self.insert_every}), got "
                             f"{duration}", token=str(duration))
        if not np.linalg.norm(self.vel) > 0:
            raise InputError("insert/stream needs a nonzero insertion velocity 'vel constant vx vy "
                             "vz' (the stream leaves the face along it)", token="vel")
        self.insertion_face = insertion_face
        self.extrude_length = None if extrude_length is None else float(extrude_length)
        self.duration = None if duration is None else int(duration)
        self._face: PlanarFace | None = None
        self._stream: tuple[int, float] | None = None     # (insert_every, slab depth), fixed once
        self._release_until = -1

    @property
    def field_name(self) -> str:
        return f"release:{self.id}"

    def _bind_face(self, sim) -> None:
        fix = sim.fixes.get(self.insertion_face)
        mesh = getattr(fix, "mesh", None)
        if mesh is None or getattr(mesh, "vertices", None) is None:
            if fix is not None:
                raise InputError(f"insertion_face '{self.insertion_face}' is not a mesh fix "
                                 "(fix mesh/surface)", token=self.insertion_face,
                                 allowed=mesh_fixes(sim))
            raise unknown("insertion_face mesh ID", self.insertion_face, mesh_fixes(sim))
        if getattr(mesh, "motions", None):
            raise InputError(f"insertion_face '{self.insertion_face}' moves (move/mesh); LIGGGHTS "
                             "does not allow a moving insertion face either",
                             token=self.insertion_face)
        face = PlanarFace(mesh.vertices, self.insertion_face)
        v = np.asarray(self.vel)
        if face.normal @ v < 0:
            face.normal = -face.normal
        vn = float(face.normal @ v)
        if vn <= 1e-6 * np.linalg.norm(v):
            raise InputError(f"{self.id}: the insertion velocity {list(self.vel)} is parallel to "
                             f"the face '{self.insertion_face}' (it needs a normal component)",
                             token="vel")
        self._face = face
        self._vn = vn

    def setup(self, sim) -> None:
        self._bind_face(sim)
        super().setup(sim)
        if not sim.state.has_field(self.field_name):
            sim.state.add_field(self.field_name, (8,))

    def _default_every(self, sim) -> int:
        if self._stream is None:
            if self.extrude_length is not None:
                every = int((self.extrude_length + _TINY) / (self._vn * sim.dt))
                if every < 1:
                    raise InputError(f"{self.id}: extrude_length {self.extrude_length:g} is "
                                     f"covered in less than one step at |v.n| = {self._vn:g}",
                                     token=str(self.extrude_length))
                self._stream = (every, self.extrude_length)
            else:
                duration = self.duration or self.insert_every
                self._stream = (self.insert_every, duration * sim.dt * self._vn)
        return self._stream[0]

    def _prepare(self, sim) -> None:
        self._default_every(sim)
        super()._prepare(sim)
        cg = sim.coarse_graining.factor
        r_max = self._dist.max_radius * cg
        if self._stream[1] < 3.0 * r_max:
            raise InputError(f"{self.id}: the extruded slab ({self._stream[1]:g} deep) must be at "
                             f"least 3 largest radii ({3 * r_max:g}) deep (as LIGGGHTS): raise "
                             "extrude_length (or insert_every, or vel)", token=self.id)

    # -- placement -----------------------------------------------------------------------
    def _sample(self, sim, r: np.ndarray) -> np.ndarray:
        face, depth = self._face, self._stream[1]
        p = face.sample(self._rng, r.shape[0])
        if self.all_in:
            p[face.edge_distance(p) < r] = np.nan
        # LIGGGHTS (fix_insert_stream.cpp generate_random): with the overlap check the centres
        # span r .. L + r behind the face (the check keeps them off the previous batch, which
        # has moved on by L); without it r .. L − r, so the batches cannot overlap
        span = depth if self.overlapcheck else depth - 2.0 * r
        d = r + self._rng.random(r.shape[0]) * span
        x = p - d[:, None] * face.normal
        x[outside_box(x, sim.box)] = np.nan
        return x

    def _volume_bounds(self, sim):
        lo, hi = self._face.bounds
        back = -self._stream[1] * self._face.normal
        return np.minimum(lo, lo + back), np.maximum(hi, hi + back)

    def _velocities(self, k: int) -> np.ndarray:
        return np.broadcast_to(self._vn * self._face.normal, (k, 3))

    def _added(self, sim, rows: np.ndarray) -> None:
        s = sim.state
        step = sim.step + 1
        rel = s.field(self.field_name)
        behind = (self._face.point - s.x[rows]) @ self._face.normal
        ride = np.floor((behind + _TINY) / (self._vn * sim.dt)).astype(np.int64)
        rel[rows, :3] = s.x[rows]
        rel[rows, 3] = step
        rel[rows, 4] = step + ride
        rel[rows, 5:] = self._vn * self._face.normal
        self._release_until = max(self._release_until, step + int(ride.max()))

    # -- the ride to the face ------------------------------------------------------------
    def end_of_step(self, sim) -> None:
        step = sim.step
        if step > self._release_until or not sim.state.has_field(self.field_name):
            return
        s = sim.state
        rel = s.field(self.field_name)
        idx = np.flatnonzero((rel[:, 3] > 0) & (rel[:, 4] >= step))
        if not idx.size:
            return
        elapsed = (step - rel[idx, 3]) * sim.dt
        s.x[idx] = rel[idx, :3] + rel[idx, 5:] * elapsed[:, None]
        s.v[idx] = rel[idx, 5:]
        s.omega[idx] = 0.0
        s.f[idx] = 0.0
        s.torque[idx] = 0.0
        out = idx[rel[idx, 4] == step]
        if out.size:
            s.v[out] = self._released_velocities(out.size)
            s.omega[out] = self.omega

    def _released_velocities(self, k: int) -> np.ndarray:
        return super()._velocities(k)

    def remove(self, sim) -> None:
        super().remove(sim)
        if sim.state.has_field(self.field_name):
            sim.state.remove_field(self.field_name)

    def _describe(self, sim) -> str:
        every, depth = self._stream
        return (f"from face {self.insertion_face} (area {self._face.area:.6g}, slab {depth:.6g} "
                f"deep, |v.n| {self._vn:.6g}): {super()._describe(sim)}")

    def reset_timestep(self, sim, old: int, new: int) -> None:
        # LIGGGHTS reset_releasedata: insertion and release steps of riding particles move too
        super().reset_timestep(sim, old, new)
        if sim.state.has_field(self.field_name):
            rel = sim.state.field(self.field_name)
            riding = rel[:, 3] > 0
            rel[riding, 3:5] += new - old
        self._release_until += new - old

    def state_dict(self) -> dict:
        state = super().state_dict()
        state.update(stream=None if self._stream is None else list(self._stream),
                     release_until=self._release_until)
        return state

    def load_state(self, state: dict) -> None:
        super().load_state(state)
        st = state["stream"]
        self._stream = None if st is None else (int(st[0]), float(st[1]))
        self._release_until = int(state["release_until"])
