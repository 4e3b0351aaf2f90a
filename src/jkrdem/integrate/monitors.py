"""Fixes that watch the run rather than move particles: ``check/timestep/gran`` and
``adapt ... atom diameter``."""
from __future__ import annotations

import numpy as np

from ..contact.summary import hertz_time, smallest_pair, smallest_rayleigh_time
from ..core.errors import InputError
from . import kernels
from .fixes import Fix


class CheckTimestep(Fix):
    """``fix ID group check/timestep/gran N fraction_rayleigh fraction_hertz [warn yes|no]``
    (LIGGGHTS): every N steps, the time step as a fraction of the Rayleigh time of the smallest
    particle and of the Hertz contact time at twice the largest particle or wall speed (two
    particles approaching head-on); a warning when either is above its limit.
    ``f_ID[1]``, ``f_ID[2]``: those fractions; ``f_ID[3]``: the largest distance a particle
    moves in one step over the smallest radius."""
    reduction = "max"
    reads_global_state = True

    def __init__(self, id: str, every: int, rayleigh_limit: float, hertz_limit: float,
                 warn: bool = True, group: str = "all"):
        super().__init__(id, group)
        if every < 1:
            raise InputError(f"check/timestep/gran: N must be >= 1, got {every}", token=str(every))
        self.every = int(every)
        self.rayleigh_limit = float(rayleigh_limit)
        self.hertz_limit = float(hertz_limit)
        self.warn = bool(warn)
        self._values = np.zeros(3)

    def setup(self, sim) -> None:
        self._measure(sim)

    def next_due(self, hook: str, sim) -> int | None:
        if hook != "end_of_step":
            return None
        return sim.step + (-sim.step) % self.every

    def end_of_step(self, sim) -> None:
        if sim.step % self.every == 0:
            self._measure(sim)

    def _wall_speed(self, sim) -> float:
        speed = 0.0
        for fix in sim.fixes.values():
            mesh = getattr(fix, "mesh", None)
            if mesh is not None and mesh.ntri:
                speed = max(speed, float(np.linalg.norm(mesh.velocity_at(mesh.vertices.reshape(-1, 3)),
                                                        axis=1).max()))
        return speed

    def _measure(self, sim) -> None:
        s = sim.state
        if s.n == 0 or not sim.materials.has("youngsModulus"):
            self._values[:] = 0.0
            return
        frac_r = sim.dt / smallest_rayleigh_time(s, sim.materials, sim.ntypes)
        v_max = max(2.0 * float(kernels.max_speed(s.v)), self._wall_speed(sim))
        t_hertz = (hertz_time(*smallest_pair(s, sim.pair.coef), v_max)
                   if v_max > 0 and sim.pair is not None else np.inf)
        frac_h = sim.dt / t_hertz
        self._values[:] = (frac_r, frac_h, 0.5 * v_max * sim.dt / float(s.radius.min()))
        if self.warn and frac_r > self.rayleigh_limit:
            sim.warn(f"step {sim.step}: time step {sim.dt:g} is {100 * frac_r:.3g}% of the "
                     f"Rayleigh time (check/timestep/gran {self.id} limit "
                     f"{100 * self.rayleigh_limit:.3g}%)")
        if self.warn and frac_h > self.hertz_limit:
            sim.warn(f"step {sim.step}: time step {sim.dt:g} is {100 * frac_h:.3g}% of the Hertz "
                     f"contact time at speed {v_max:.3g} (check/timestep/gran {self.id} limit "
                     f"{100 * self.hertz_limit:.3g}%)")

    def compute_vector(self, sim) -> np.ndarray:
        return self._values.copy()


class AdaptDiameter(Fix):
    """``fix ID group adapt N atom diameter v_name [reset yes|no]``: every N steps the diameter
    of the group's particles is set from an atom-style variable; the mass follows at constant
    density (LAMMPS/LIGGGHTS). ``reset yes`` (default no) restores the diameters when the fix
    is removed."""

    def __init__(self, id: str, every: int, variable: str, reset: bool = False,
                 group: str = "all"):
        super().__init__(id, group)
        if every < 1:
            raise InputError(f"fix adapt: N must be >= 1, got {every}", token=str(every))
        self.every = int(every)
        self.variable = variable
        self.reset = bool(reset)
        self._original = None

    def setup(self, sim) -> None:
        if sim.variables is None or sim.variables.style(self.variable) != "atom":
            raise InputError(f"fix adapt {self.id}: 'v_{self.variable}' is not an atom-style "
                             "variable", token=f"v_{self.variable}")
        if self._original is None:
            self._original = (sim.state.id.copy(), sim.state.radius.copy())

    def next_due(self, hook: str, sim) -> int | None:
        if hook != "pre_exchange":
            return None
        return sim.step + (-(sim.step + 1)) % self.every

    def pre_exchange(self, sim) -> None:
        # the new size takes effect before the neighbour check, as LAMMPS's pre_force hook does
        if (sim.step + 1) % self.every:
            return
        rows = sim.group_rows(self.group)
        diameter = sim.variables.evaluate_atom(self.variable)[rows]
        if np.any(diameter <= 0) or not np.all(np.isfinite(diameter)):
            raise InputError(f"fix adapt {self.id}: v_{self.variable} gives a diameter <= 0 or "
                             "not finite", token=f"v_{self.variable}")
        s = sim.state
        s.radius[rows] = 0.5 * diameter
        s.update_mass(rows)
        sim.neighbor.force_rebuild()

    def particles_renumbered(self, sim, old_ids: np.ndarray) -> None:
        if self._original is None:
            return
        ids, radius = self._original
        at = np.minimum(np.searchsorted(old_ids, ids), max(old_ids.size - 1, 0))
        alive = old_ids[at] == ids if old_ids.size else np.zeros(ids.shape, dtype=bool)
        self._original = ((at + 1)[alive].astype(np.int64), radius[alive])

    def remove(self, sim) -> None:
        if self.reset and self._original is not None:
            ids, radius = self._original
            s = sim.state
            keep = np.isin(ids, s.id)
            rows = s.index_of(ids[keep])
            s.radius[rows] = radius[keep]
            s.update_mass(rows)
