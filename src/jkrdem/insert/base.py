"""What every insertion fix shares (LIGGGHTS ``fix_insert.cpp``): the schedule, the random
stream, drawing particles from the distribution, placing them with or without overlap check,
adding them, counting, logging and the state a restart needs.

Schedule, as LIGGGHTS: the first insertion is at the first step after the fix was declared
(LIGGGHTS ``first_ins_step = ntimestep + 1``; ``start N`` moves it), so a run inserts on its
first step; then every ``insert_every`` steps (``once``: never again) until the target is met.
Steps are numbered as LIGGGHTS' ``ntimestep`` during a step, i.e. ``sim.step + 1`` while the step
runs. Insertion happens in ``pre_exchange``, after the drift and before the neighbour check, so
the new particles get forces on the step they appear.

Placement, as LIGGGHTS: particles are placed one after the other, largest first, each with up
to ``maxattempt`` random candidates tried against what is already there and what this step
placed (overlap.py) before the next particle's turn. The candidates are drawn in batches of 10
per particle (vectorised); a pass stops at the first particle whose batch found no room, and
the next pass starts with it, so the order is kept as in LIGGGHTS (a particle keeps its turn
until it is placed). As in LIGGGHTS the step has one budget of n·maxattempt tries shared by
its n particles. Particles that found no room are not inserted (a warning, and the
count in the run summary).

Velocities: ``vel constant`` as given; ``vel uniform|gaussian mean fluct`` draws mean ± fluct
(uniform) or mean + fluct·N(0,1) per particle and component from the fix's stream (LIGGGHTS
honours the fluctuation only in insert/stream). Logging: LIGGGHTS prints a line per insertion
step by default; here only with ``verbose yes``, and otherwise one summary line per run,
``ID: inserted k particles in m insertion steps (total T of N)``.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from ..integrate.fixes import Fix
from .distribution import ParticleDistributionDiscrete
from .overlap import OverlapGrid
from .templates import new_rng, rng_state, set_rng_state

_NEVER = 1 << 62      # next_due of a fix with no insertion ahead

VEL_STYLES = ("constant", "uniform", "gaussian")
_BATCH = 10     # candidates drawn per particle at once: a particle uses its tries before the next


class InsertFix(Fix):
    """Base of ``insert/pack``, ``insert/stream``, ``insert/rate/region``.

    ``insert_every`` None means the style's default; 0 means ``once``.
    ``vel`` is (style, mean, fluctuation): LIGGGHTS ``vel constant|uniform|gaussian``.
    """

    STYLE = "insert"

    def __init__(self, id: str, seed: int, distribution: str, group: str = "all", *,
                 insert_every: int | None = None, maxattempt: int = 50,
                 overlapcheck: bool = True, all_in: bool = False,
                 vel=("constant", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
                 omega=(0.0, 0.0, 0.0), start: int | None = None, verbose: bool = False):
        super().__init__(id, group)
        if int(maxattempt) < 1:
            raise InputError(f"maxattempt must be >= 1, got {maxattempt}", token=str(maxattempt))
        if insert_every is not None and int(insert_every) < 0:
            raise InputError(f"insert_every must be >= 0 or once, got {insert_every}",
                             token=str(insert_every))
        style, mean, fluct = vel
        if style not in VEL_STYLES:
            raise InputError(f"unknown vel style '{style}'", token=style, allowed=VEL_STYLES)
        self.seed = int(seed)
        self.distribution = distribution
        self.insert_every = None if insert_every is None else int(insert_every)
        self.maxattempt = int(maxattempt)
        self.overlapcheck = bool(overlapcheck)
        self.all_in = bool(all_in)
        self.vel_style = style
        self.vel = tuple(float(c) for c in mean)
        self.vel_fluct = tuple(float(c) for c in fluct)
        self.omega = tuple(float(c) for c in omega)
        self.start = None if start is None else int(start)
        self.verbose = bool(verbose)
        self._rng = new_rng(self.seed)
        self._dist: ParticleDistributionDiscrete | None = None
        self._next: int | None = None        # next insertion step; -1 when finished
        self._every = 0                       # insert_every in effect (after defaults)
        self._ninserted = 0
        self._mass_inserted = 0.0
        self._missed = 0                      # particles that found no room, all runs
        self._run = [0, 0, 0]                 # this run: insertion steps, inserted, missed
        self._said_start = False

    # -- to be provided by the styles ----------------------------------------------------
    def _default_every(self, sim) -> int:
        return 0

    def _count(self, sim) -> int:
        """Particles to insert on this insertion step."""
        raise NotImplementedError

    def _sample(self, sim, r: np.ndarray) -> np.ndarray:
        """One candidate centre per radius (NaN rows: no valid candidate)."""
        raise NotImplementedError

    def _volume_bounds(self, sim) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounds of the insertion volume (which existing particles may overlap)."""
        raise NotImplementedError

    def _finished(self) -> bool:
        return False

    def _target_text(self) -> str:
        return ""

    def _describe(self, sim) -> str:
        return ""

    def _prepare(self, sim) -> None:
        """Style set-up once the distribution and the schedule are known (rates, counts)."""

    def _added(self, sim, rows: np.ndarray) -> None:
        """Hook after particles were added at ``rows`` (stream: the release bookkeeping)."""

    # -- set-up --------------------------------------------------------------------------
    def setup(self, sim) -> None:
        dist = sim.fixes.get(self.distribution)
        if not isinstance(dist, ParticleDistributionDiscrete):
            names = [k for k, f in sim.fixes.items() if isinstance(f, ParticleDistributionDiscrete)]
            raise unknown("distributiontemplate", self.distribution, names)
        dist.bind(sim)
        self._dist = dist
        if self._next is None:
            if self.start is not None and self.start < sim.step + 1:
                raise InputError(f"{self.id}: 'start' step {self.start} is before the next step "
                                 f"{sim.step + 1}", token=str(self.start))
            self._next = self.start if self.start is not None else sim.step + 1
        elif 0 < self._next < sim.step + 1:
            # reset_timestep jumped past the next insertion step: insert at the next step
            sim.warn(f"{self.id}: the step moved past its next insertion step {self._next}; "
                     f"inserting at step {sim.step + 1} instead")
            self._next = sim.step + 1
        self._every = self.insert_every if self.insert_every is not None else self._default_every(sim)
        self._prepare(sim)
        if self._run[0]:            # the previous run ended without an end_of_run call
            self.end_of_run(sim)
        self._run = [0, 0, 0]
        if not self._said_start:
            self._said_start = True
            sim.log(f"{self.id}: {self.STYLE}: {self._describe(sim)}")

    def remove(self, sim) -> None:
        if self._run[0]:
            self.end_of_run(sim)

    # -- one insertion step --------------------------------------------------------------
    def next_due(self, hook: str, sim) -> int | None:
        if hook != "pre_exchange":
            return None
        return self._next - 1 if self._next is not None and self._next > 0 else _NEVER

    def needs_all_particles(self, sim) -> bool:
        return self._next == sim.step + 1

    def pre_exchange(self, sim) -> None:
        step = sim.step + 1
        if self._next is None or self._next != step:
            return
        n = max(int(self._count(sim)), 0)
        done = self._insert(sim, n, step) if n else 0
        self._run[0] += 1
        self._run[1] += done
        self._run[2] += n - done
        if self._every > 0 and not self._finished():
            self._next = step + self._every
        else:
            self._next = -1

    def _insert(self, sim, n: int, step: int) -> int:
        cg = sim.coarse_graining.factor
        r, rho, types, _ = self._dist.draw(n, cg)
        x = self._place(sim, r)
        ok = np.isfinite(x[:, 0])
        k = int(ok.sum())
        mass = 0.0
        if k < n:
            self._missed += n - k
            sim.warn(f"{self.id}: {self.STYLE} could not place every particle without overlap "
                     f"(maxattempt {self.maxattempt}); see the run summary for how many")
        if k:
            s = sim.state
            mask = 1 | sim.group_bit(self.group) | sim.group_bit(self._dist.group)
            for g in set(self._dist.template_groups()):
                mask |= sim.group_bit(g)
            first = s.n
            s.add(x[ok], r[ok], rho[ok], type=types[ok], v=self._velocities(k),
                  omega=np.asarray(self.omega), mask=mask)
            rows = np.arange(first, s.n)
            self._ninserted += k
            mass = float(s.mass[rows].sum())
            self._mass_inserted += mass
            self._added(sim, rows)     # the step loop widens the JKR reach for newcomers
        if self.verbose:
            missed = f", {n - k} found no room" if k < n else ""
            sim.log(f"{self.id}: step {step}: inserted {k} particles (mass {mass:.6g}){missed}; "
                    f"total {self._ninserted}{self._target_text()}, mass {self._mass_inserted:.6g}")
        return k

    def _place(self, sim, r: np.ndarray) -> np.ndarray:
        """Centres for the radii ``r`` (NaN rows: no room found)."""
        n = r.shape[0]
        x = np.full((n, 3), np.nan)
        pending = np.arange(n)
        grid = None
        if self.overlapcheck:
            lo, hi = self._volume_bounds(sim)
            s = sim.state
            r_new = float(r.max())
            reach = s.radius + r_new
            near = np.all(sim.box.periodic | ((s.x >= lo - reach[:, None]) &
                                              (s.x <= hi + reach[:, None])), axis=1)
            r_max = max(r_new, float(s.radius[near].max()) if near.any() else 0.0)
            grid = OverlapGrid(sim.box, lo - 2 * r_max, hi + 2 * r_max, r_max,
                               int(near.sum()) + n)
            grid.add(s.x[near], s.radius[near])
        # one budget of n·maxattempt tries for the whole step, as LIGGGHTS: a particle that is
        # hard to place may use the tries the easy ones did not need
        budget = n * self.maxattempt
        spent = 0
        while pending.size and spent < budget:
            m = pending.size
            tries = max(1, min(_BATCH, (budget - spent) // m))
            cand = self._sample(sim, np.repeat(r[pending], tries))
            if grid is not None:
                # in order, as LIGGGHTS: a particle keeps its turn until it is placed or the
                # budget is spent, so smaller ones cannot fill the room of a larger one first
                took, tried = grid.place(cand, r[pending])
                spent += tried * tries
            else:
                ok = np.isfinite(cand).all(axis=1).reshape(m, tries)
                took = np.where(ok.any(axis=1), ok.argmax(axis=1), -1)
                spent += m * tries
            hit = took >= 0
            x[pending[hit]] = cand.reshape(m, tries, 3)[np.flatnonzero(hit), took[hit]]
            pending = pending[~hit]
        return x

    def _velocities(self, k: int) -> np.ndarray:
        mean = np.asarray(self.vel)
        fluct = np.asarray(self.vel_fluct)
        if self.vel_style == "uniform":
            return mean + fluct * (2.0 * self._rng.random((k, 3)) - 1.0)
        if self.vel_style == "gaussian":
            return mean + fluct * self._rng.standard_normal((k, 3))
        return np.broadcast_to(mean, (k, 3))

    # -- reporting -----------------------------------------------------------------------
    def end_of_run(self, sim) -> None:
        """One summary line per run in which this fix had an insertion step."""
        steps, done, missed = self._run
        if steps:
            extra = f"; {missed} found no room" if missed else ""
            sim.log(f"{self.id}: inserted {done} particles in {steps} insertion step"
                    f"{'s' * (steps != 1)} (total {self._ninserted}{self._target_text()}){extra}")
        self._run = [0, 0, 0]

    @property
    def inserted(self) -> int:
        return self._ninserted

    @property
    def mass_inserted(self) -> float:
        return self._mass_inserted

    @property
    def next_insertion(self) -> int | None:
        return self._next

    def reset_timestep(self, sim, old: int, new: int) -> None:
        # LIGGGHTS FixInsert::reset_timestep: the next insertion keeps its distance in steps
        if self._next is not None and self._next > 0:
            self._next += new - old

    # -- restarts ------------------------------------------------------------------------
    def state_dict(self) -> dict:
        return {"rng": rng_state(self._rng), "next": self._next, "ninserted": self._ninserted,
                "mass_inserted": self._mass_inserted, "missed": self._missed}

    def load_state(self, state: dict) -> None:
        set_rng_state(self._rng, state["rng"])
        self._next = None if state["next"] is None else int(state["next"])
        self._ninserted = int(state["ninserted"])
        self._mass_inserted = float(state["mass_inserted"])
        self._missed = int(state["missed"])
