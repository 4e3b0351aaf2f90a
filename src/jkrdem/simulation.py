"""The :class:`Simulation`: owns the state and the ordered operations, runs the step loop.

One time step (data flows one way): half-kick v, ω → drift x → rebuild neighbours if some
particle moved more than skin/2 (history carried) → contact forces → wall and body forces →
half-kick → checks. No Python loop over particles or contacts: every stage is a kernel call.
"""
from __future__ import annotations

import sys
import time
from typing import Iterable

import numba
import numpy as np

from .contact import precompile
from .contact.diagnostics import DEEP_OVERLAP, contact_counts, start_overlaps
from .contact.model import ContactModel
from .contact.pair import PairInteraction
from .core.box import Box
from .core.coarse_graining import CoarseGraining
from .core.errors import InputError, SimulationError, finite_number, unknown
from .core.materials import Materials
from .core.state import ParticleState
from .core.units import get_units
from .integrate import kernels
from .neighbor import carry
from .integrate.fixes import Fix
from .integrate.plan import StepPlan, adds_force_only, plan_step
from .io.resume import ResumePoint
from .neighbor import NeighborList
from .parallel import ThreadAdvisor
from .walls.primitive import fuse_primitive_walls
from . import report

_DEFAULT_SKIN = {"si": 0.001, "cgs": 0.1}        # LAMMPS defaults
_DEFAULT_DT = {"si": 1e-8, "cgs": 1e-8}
# below this many particles a parallel launch costs more than it saves (and waits on any busy core)
_SERIAL_BELOW = 2000
EXTRACTABLE = ("id", "type", "x", "v", "omega", "f", "torque", "radius", "mass", "density", "image")
_MAX_GROUPS = 32
_NO_OUTPUT = 1 << 62


class Simulation:
    """A DEM simulation. Build it from Python or with LIGGGHTS commands via :meth:`command`.

    >>> sim = Simulation(units="si", quiet=True)
    >>> sim.create_box((0, 0, 0), (0.01, 0.01, 0.01), ntypes=1, boundary=("p", "p", "f"))
    >>> ids = sim.add_particles([[0.005, 0.005, 0.005]], radius=0.001, density=2500.0)
    >>> sim.extract("mass").round(12).tolist()
    [1.0472e-05]
    """

    def __init__(self, units: str = "si", *, quiet: bool = False):
        self.units = get_units(units)
        self.materials = Materials(self.units)
        self.quiet = quiet
        self.box: Box | None = None
        self.boundary: tuple[str, str, str] = ("p", "p", "p")
        self.ntypes = 0
        self.state = ParticleState()
        self.neighbor = NeighborList(_DEFAULT_SKIN[self.units.name])
        self.pair: PairInteraction | None = None
        self.fixes: dict[str, Fix] = {}
        self.groups: dict[str, int] = {"all": 1}
        self.regions: dict[str, object] = {}
        self.dt = _DEFAULT_DT[self.units.name]
        self.step = 0
        self.time = 0.0
        self.messages: list[str] = []
        self._warned: set[str] = set()
        self._said: dict[str, object] = {}   # summary_changed: what was logged, per topic
        self._front_end = None       # the command translator, made by command_runner()
        # None: all cores numba sees, but one thread below _SERIAL_BELOW particles
        self.threads: int | None = None
        self._advisor = None
        # outputs (dumps, thermo) and computes, by ID; the script layer sets ``variables``
        self.outputs: dict[str, object] = {}
        self.computes: dict[str, object] = {}
        self.variables = None
        self.check_mode = False      # ``jkrdem check``: runs validate and set up, nothing more
        self.log_stream = None       # a text file that receives every log line (log.jkrdem)
        self.script_progress = None  # report.ScriptProgress while a script of known length runs
        self._resume: ResumePoint | None = None   # what the forces were computed for
        self._restart_fix_state: dict[str, tuple[str, dict]] = {}   # see keep_fix_states
        self._layout_seen = -1
        self._report_pending = False
        self.step_plan = StepPlan()  # which passes the integrator fuses (integrate/plan.py)
        self.moved_hint = None       # this step's displacement test, when the drift did it
        self.moved_stats = None      # and its |u|max² and box of displacements (MPI)
        self.bad_hint = None         # bad particles this step, when the drift counted them
        self._hook_cache: dict = {}
        self._next_output = None     # step of the next dump/thermo line (None: work it out)
        self.kick_pending = False    # the last step's kick waits for the next drift (plan.py)
        self._run_end = 0            # the step the current run ends on (its last kick is made)
        self.threads_now = 1         # numba threads of the running step (read once per change)
        self.write_policy = None     # where outputs may go (io/confine.py; the CLI confines)
        self._script = None          # the script front end of command()/file() (script/runner)
        # MPI ranks (``mpiexec -n N``): None on one process; the decomposition made at a run
        from .domain import world
        self.comm = world()
        self.domain = None
        self.processors: tuple = (None, None, None)      # ``processors Px Py Pz`` (None: *)
        self.processor_cuts: dict = {}       # ``balance``: axis -> cuts (fractions of the box)
        if self.comm is not None and self.comm.Get_rank() != 0:
            self.quiet = True            # rank 0 speaks for all

    # -- messages -------------------------------------------------------------------------
    def log(self, text: str) -> None:
        """One line to the screen (unless ``quiet``), the log file and ``messages``."""
        self.messages.append(text)
        if self.log_stream is not None:
            self.log_stream.write(text + "\n")
            self.log_stream.flush()
        if not self.quiet:
            print(text, flush=True)

    def warn(self, text: str, once: bool = True) -> None:
        """``WARNING: text`` as a log line; ``once``: a text already warned is not repeated."""
        if once and text in self._warned:
            return
        self._warned.add(text)
        self.log(f"WARNING: {text}")

    def summary_changed(self, key, topic: str = "models") -> bool:
        """Whether the start-up summary ``topic`` (the models, the neighbour grids) described
        by ``key`` is new (then it is remembered): a run where it did not change does not log
        it again."""
        if self._said.get(topic) == key:
            return False
        self._said[topic] = key
        return True

    # -- building -------------------------------------------------------------------------
    def set_units(self, name: str) -> None:
        """``units si|cgs``: the unit system every number is read in (before the box). Starts
        over what depends on it: new materials (``coarse_graining`` back to ℓ = 1), the unit
        system's default skin and time step."""
        if self.box is not None:
            raise InputError("units must be set before the box is created", command="units")
        self.units = get_units(name)
        soft = self.materials.soft_particles
        self.materials = Materials(self.units, soft_particles=soft)
        self.neighbor = NeighborList(_DEFAULT_SKIN[self.units.name])
        self.dt = _DEFAULT_DT[self.units.name]

    def set_boundary(self, styles: Iterable[str]) -> None:
        """``boundary x y z``: ``p`` periodic, ``f`` fixed, ``s``/``m`` shrink-wrapped."""
        from .core.box import parse_boundary
        if self.box is not None:
            raise InputError("boundary must be set before the box is created", command="boundary")
        self.boundary = tuple(parse_boundary(styles))

    def create_box(self, lo, hi, ntypes: int, boundary: Iterable[str] | None = None) -> Box:
        """The box from ``lo`` to ``hi`` (length units) with ``ntypes`` atom (material) types."""
        if self.box is not None:
            raise InputError("the box exists already", command="create_box")
        if int(ntypes) < 1:
            raise InputError(f"number of atom types must be >= 1, got {ntypes}")
        if boundary is not None:
            self.set_boundary(boundary)
        self.box = Box(lo, hi, self.boundary)
        self.ntypes = int(ntypes)
        return self.box

    def add_particles(self, x, radius, density, *, type=1, v=None, omega=None) -> np.ndarray:
        """Spheres at ``x`` (n, 3) of ``radius`` (length) and ``density`` (mass/length³),
        atom ``type``, velocity ``v`` (length/time) and spin ``omega`` (rad/time); scalars
        broadcast. Returns their ids."""
        if self.box is None:
            raise InputError("create the box before adding particles")
        t = np.atleast_1d(np.asarray(type))
        if np.any(t < 1) or np.any(t > self.ntypes):
            raise InputError(f"atom type must be in 1..{self.ntypes}, got {type}")
        return self.state.add(x, radius, density, type=type, v=v, omega=omega)

    def _check_image_range(self) -> None:
        """Positions so far out along a periodic axis that their image count would overflow
        (the int32 of LAMMPS' image flags) cannot be wrapped back: refused, naming one."""
        box = self.box
        s = self.state
        for ax in np.flatnonzero(box.periodic):
            images = np.abs(s.x[:, ax] - box.lo[ax]) / box.length[ax] if s.n else np.zeros(0)
            if images.size and not images.max() < 1e9:
                k = int(np.argmax(images))
                raise InputError(f"particle {int(s.id[k])} at {'xyz'[ax]} = {s.x[k, ax]:g} lies "
                                 f"{images[k]:.3g} periodic box lengths away: it cannot be "
                                 "wrapped into the box", token=f"{s.x[k, ax]:g}")

    def _check_fits_box(self, radius: np.ndarray) -> None:
        """A sphere wider than the box (along an axis that does not follow the particles) is a
        unit mistake (a diameter in mm given in m), not a particle. Checked when a run starts:
        ``create_atoms`` makes LAMMPS' diameter 1 first and ``set`` changes it after."""
        box = self.box
        fixed = ~box.shrink_wrapped
        radius = radius[np.isfinite(radius)]       # the others are refused by the state
        if radius.size and fixed.any():
            widest = 2.0 * float(radius.max())
            ax = int(np.flatnonzero(fixed)[np.argmin(box.length[fixed])])
            if widest > box.length[ax]:
                raise InputError(f"a particle of diameter {widest:g} is wider than the box "
                                 f"({box.length[ax]:g} along {'xyz'[ax]}); check the units",
                                 token=f"{widest:g}")

    def set_property(self, name: str, kind: str, values) -> None:
        """``fix property/global name kind values...``"""
        self.materials.set(name, kind, values, ntypes=self.ntypes or None)

    def set_soft_particles(self, on: bool) -> None:
        """``soft_particles yes``: Young's moduli below the unit system's limit are warned,
        not refused."""
        self.materials.soft_particles = bool(on)

    def set_pair_model(self, model: ContactModel | str) -> None:
        """``pair_style gran model ...``: the particle–particle contact model."""
        self.pair = PairInteraction(model)

    def set_neighbor(self, skin: float, style: str | None = None) -> None:
        """``neighbor skin bin|multi``. The list object (and the contact history it holds) stays:
        a new skin only takes effect at the next build, which carries the history over.

        ``bin`` (and ``nsq``) split the particles into size collections by themselves when the
        largest radius is more than twice the smallest (``neighbor/collections.py``); ``multi``
        keeps the collections set by :meth:`set_neighbor_collections` (size-based by default).
        None keeps the style."""
        if not finite_number(skin, "neighbor skin") >= 0:
            raise InputError(f"neighbor skin must be >= 0, got {skin}", token=str(skin))
        self.neighbor.skin = float(skin)
        if style is not None:
            if style not in ("bin", "multi", "nsq"):
                raise unknown("neighbor style", style, ("bin", "multi", "nsq"))
            if style != "multi":
                from .neighbor.collections import CollectionSpec
                self.neighbor.collections = CollectionSpec()
            self.neighbor.style = "multi" if style == "multi" else "bin"

    def set_neighbor_collections(self, *, interval=None, types=None) -> None:
        """``neigh_modify collection/interval N d1 ... dN`` (``interval``: diameter bounds,
        ascending; a particle belongs to the first at least its diameter) or
        ``collection/type N ...`` (``types``: one list of atom types per collection); both need
        ``set_neighbor(skin, "multi")`` first, as in LAMMPS."""
        from .neighbor.collections import CollectionSpec
        if (interval is None) == (types is None):
            raise InputError("give either interval or types for the neighbour collections")
        if self.neighbor.style != "multi":
            raise InputError("neighbour collections need the 'multi' neighbor style first "
                             "(neighbor SKIN multi), as in LAMMPS")
        self.neighbor.collections = (CollectionSpec.interval(interval) if interval is not None
                                     else CollectionSpec.types(types))

    def set_neighbor_schedule(self, every: int | None = None, delay: int | None = None,
                              check: bool | None = None) -> None:
        """``neigh_modify every N delay M check yes|no`` (None keeps the current value)."""
        nl = self.neighbor
        nl.every = nl.every if every is None else int(every)
        nl.delay = nl.delay if delay is None else int(delay)
        nl.check = nl.check if check is None else bool(check)

    def set_coarse_graining(self, l: float, model_check: str = "error",
                            adhesion_scaling: str = "linear") -> None:
        """``coarsegraining ℓ [model_check error|warn|off] [adhesion_scaling linear|quadratic]``
        (docs/spec.md §8): :attr:`coarse_graining` becomes that setting (the insertion
        commands multiply the radii they insert by ℓ), the neighbour skin is scaled by ℓ
        (relative to the previous ℓ, so calling it again does not compound), and every
        coefficient table multiplies the JKR work of adhesion by ℓ (``adhesion_scaling
        quadratic``: by ℓ², which keeps the Bond number F_c/mg). Hertz and Hooke need no change.
        Rolling friction, bonds and sjkr have no known scaling: ``model_check`` error (default)
        refuses them, warn warns, off is silent. Each scaling is stated in the log. May come
        before ``create_box``, as in LIGGGHTS."""
        cg = CoarseGraining(l, model_check, adhesion_scaling)
        old = self.coarse_graining.factor
        skin_before = self.neighbor.skin
        self.neighbor.skin = skin_before / old * cg.factor
        self.materials.coarse_graining = cg
        for line in cg.log_lines(skin_before, self.neighbor.skin):
            self.log(line)

    @property
    def coarse_graining(self) -> CoarseGraining:
        """The ``coarsegraining`` setting (ℓ = ``.factor``), kept with the materials."""
        return self.materials.coarse_graining

    def set_velocity(self, rows, v, *, add: bool = False) -> None:
        """``velocity GROUP set vx vy vz``: components given as None are left as they are."""
        for d, value in enumerate(v):
            if value is None:
                continue
            if add:
                self.state.v[rows, d] += value
            else:
                self.state.v[rows, d] = value

    def add_fix(self, fix: Fix) -> Fix:
        """Add a fix (integrator, gravity, wall, insertion, ...); an ID in use is replaced.
        A fix declared again after ``read_restart`` takes back its stored state."""
        self._hook_cache.clear()
        if fix.id in self.fixes:
            self.unfix(fix.id)
        self.group_bit(fix.group)
        self.fixes[fix.id] = fix
        saved = self._restart_fix_state.pop(fix.id, None)
        if saved is not None and saved[0] == type(fix).__name__:
            fix.load_state(saved[1])
        return fix

    def keep_fix_states(self, states: dict[str, tuple[str, dict]]) -> None:
        """Fix state read from a restart, as {fix ID: (style class name, state)}: the script
        declares its fixes again after ``read_restart``, and each one declared with the same
        ID and style takes its state back in :meth:`add_fix`."""
        self._restart_fix_state = dict(states)

    def unfix(self, fix_id: str) -> None:
        """``unfix ID``: remove a fix (its per-particle fields go with it)."""
        if fix_id not in self.fixes:
            raise unknown("fix ID", fix_id, self.fixes, command="unfix")
        self._hook_cache.clear()
        self.fixes.pop(fix_id).remove(self)

    def define_group(self, name: str, rows) -> None:
        """Static group of the particles at ``rows`` (as LAMMPS, membership is not updated)."""
        if name not in self.groups:
            if len(self.groups) >= _MAX_GROUPS:
                raise InputError(f"at most {_MAX_GROUPS} groups can be defined")
            self.groups[name] = 1 << len(self.groups)
        bit = self.groups[name]
        mask = self.state.mask
        mask[rows] |= bit

    def group_bit(self, name: str) -> int:
        """The bit of group ``name`` in the particles' ``mask``."""
        if name not in self.groups:
            raise unknown("group", name, self.groups)
        return self.groups[name]

    def group_rows(self, name: str) -> np.ndarray:
        """Rows (``state`` order) of the particles in group ``name``."""
        return np.flatnonzero(self.state.mask & self.group_bit(name))

    @property
    def dt(self) -> float:
        """The time step Δt (time units of the unit system; > 0)."""
        return self._dt

    @dt.setter
    def dt(self, value: float) -> None:
        value = finite_number(value, "time step")
        if not value > 0.0:
            raise InputError(f"the time step must be > 0, got {value!r}", token=str(value),
                             command="timestep")
        self._dt = value

    def set_attribute(self, rows, name: str, value: float) -> None:
        """``set ... diameter|density|x|y|z|vx|vy|vz value`` on the given particle rows."""
        s = self.state
        if name != "type":
            value = finite_number(value, name)
        if name == "diameter":
            if value <= 0:
                raise InputError(f"diameter must be positive, got {value}")
            s.radius[rows] = 0.5 * value
            s.update_mass(rows)
        elif name == "density":
            if value <= 0:
                raise InputError(f"density must be positive, got {value}")
            s.density[rows] = value
            s.update_mass(rows)
        elif name in ("x", "y", "z"):
            s.x[rows, "xyz".index(name)] = value
        elif name in ("vx", "vy", "vz"):
            s.v[rows, "xyz".index(name[1])] = value
        elif name in ("omegax", "omegay", "omegaz"):
            s.omega[rows, "xyz".index(name[-1])] = value
        elif name == "type":
            if not 1 <= int(value) <= self.ntypes:
                raise InputError(f"atom type must be in 1..{self.ntypes}, got {value}")
            s.type[rows] = int(value)
        else:
            raise unknown("set keyword", name, ("diameter", "density", "x", "y", "z", "vx", "vy",
                                                 "vz", "omegax", "omegay", "omegaz", "type"))

    # -- running --------------------------------------------------------------------------
    # -- the script language (LAMMPS Python module semantics) ----------------------------
    # (imported where first used: importing the core does not load the script layer)
    def command_runner(self):
        """The translator of commands into calls on this simulation (``commands/``), made on
        first use and shared by every script front end of it."""
        if self._front_end is None:
            from .commands import CommandRunner
            self._front_end = CommandRunner(self)
        return self._front_end

    def script_runner(self):
        """The script front end these calls share with ``jkrdem run`` (one implementation:
        variables, ``$``-substitution, ``include``, ``if``, ``jump``/``label``, ``print``,
        ``&`` continuation): the first one made on this simulation, else a new one."""
        if self._script is None:
            from .script.runner import ScriptRunner
            ScriptRunner(self, thermo=False)        # adopted by use_script_runner
        return self._script

    def use_script_runner(self, runner) -> None:
        """Each new script front end says so here: the first one also runs the lines of
        :meth:`command` and :meth:`file`, so that they see its variables."""
        if self._script is None:
            self._script = runner

    def command(self, line: str) -> None:
        """Run one line of the script language, as the LAMMPS Python module's ``command``;
        a mistake raises :class:`jkrdem.InputError` (``command: message``)."""
        self.script_runner().run_text(line, None)

    def commands_list(self, lines: Iterable[str]) -> None:
        """Run several lines in order (LAMMPS ``commands_list``); a line ending in ``&`` goes
        on in the next, as in a script."""
        self.script_runner().run_text("\n".join(lines), "<commands_list>")

    def commands_string(self, text: str) -> None:
        """Run a block of lines, as if it were a script (LAMMPS ``commands_string``)."""
        self.script_runner().run_text(text, "<commands_string>")

    def file(self, path: str) -> None:
        """Run an input script file (LAMMPS ``file``); relative names inside it are found
        from the working folder, then from the script's folder."""
        self.script_runner().run_file(path)

    def extract_variable(self, name: str):
        """A variable's value now: float for equal-style (and index/loop/string values that
        are numbers), str for other string values, a numpy array by particle id for atom-style
        (LAMMPS ``extract_variable``)."""
        store = self.script_runner().variables
        if name not in store.names():
            raise unknown("variable", name, store.names())
        if store.style(name) == "atom":
            values = store.evaluate_atom(name)
            return values[np.argsort(self.state.id, kind="stable")]
        if store.style(name) == "equal":
            return store.number(name)           # full precision, not the %.15g of ${name}
        text = store.value(name)
        try:
            return float(text)
        except ValueError:
            return text

    def extract_compute(self, compute_id: str):
        """A compute's result now: its global scalar, else its global vector, else its
        per-atom values ordered by particle id, else its local rows (LAMMPS
        ``extract_compute``; which one a compute has is fixed by its style)."""
        if compute_id not in self.computes:
            raise unknown("compute", compute_id, self.computes)
        c = self.computes[compute_id]
        if getattr(c, "scalar", False):
            return float(c.compute_scalar(self))
        if getattr(c, "vector_size", 0):
            return np.asarray(c.compute_vector(self))
        if getattr(c, "peratom_cols", None) is not None:
            return np.asarray(c.compute_peratom(self))[np.argsort(self.state.id, kind="stable")]
        return np.asarray(c.compute_local(self))

    def get_thermo(self, keyword: str) -> float:
        """One thermo keyword's value now (``step``, ``atoms``, ``ke``, ``c_ID``, ``v_name``
        ...; LAMMPS ``get_thermo``)."""
        from .io.thermo import thermo_keyword
        return thermo_keyword(self, keyword)

    def run(self, steps: int, progress: bool | None = None) -> None:
        """Advance ``steps`` time steps; ``run(0)`` only computes forces (as LAMMPS)."""
        if isinstance(steps, bool) or not (isinstance(steps, (int, np.integer)) or (
                isinstance(steps, (float, np.floating)) and float(steps).is_integer())):
            raise InputError(f"run needs a whole number of steps, got {steps!r}", token=str(steps),
                             command="run")
        steps = int(steps)
        if steps < 0:
            raise InputError(f"run needs a number of steps >= 0, got {steps}", command="run")
        previous = numba.get_num_threads()
        advisor = None
        if self.threads is not None:
            numba.set_num_threads(min(self.threads, numba.config.NUMBA_NUM_THREADS))
        elif self.state.n < _SERIAL_BELOW or steps == 0:
            numba.set_num_threads(1)
        else:
            advisor = ThreadAdvisor(numba.config.NUMBA_NUM_THREADS)
            numba.set_num_threads(advisor.start())
        self._advisor = advisor
        self.threads_now = numba.get_num_threads()
        try:
            self._setup()
            if self.check_mode:
                for out in list(self.outputs.values()):
                    out.check(self)      # unknown c_ID / v_name in thermo or dumps, no writing
                return
            self._start_outputs()
            start = time.perf_counter()
            self._run_end = self.step + steps
            if steps:
                show = (not self.quiet and sys.stdout.isatty()) if progress is None else progress
                script = self.script_progress
                if show and script is not None:
                    report.run_in_script_bar(self, steps, script)
                elif show:
                    report.run_with_progress(self, steps)
                elif progress is None and not self.quiet:
                    report.run_with_progress_lines(self, steps, script)   # a batch job's log
                else:
                    for _ in range(steps):
                        self.advance()
                if script is not None:
                    script.finish_run(steps, time.perf_counter() - start)
                self.bad_hint = None
                self._check_state()      # the last kick has not been checked by a drift
            if self.domain is not None:
                self._make_pending_kick()
                self.domain.end_run(self)    # every rank holds every particle again
            if steps:
                report.end_of_run_checks(self)
                for fix in list(self.fixes.values()):
                    fix.end_of_run(self)
            for out in list(self.outputs.values()):
                if self.writes_output or getattr(out, "per_rank", False):
                    out.end_run(self)
            if steps:
                report.run_summary(self, steps, time.perf_counter() - start)
            self._resume = ResumePoint.now(self) if self.domain is None else None
        finally:
            self._make_pending_kick()       # an interrupted run leaves a consistent state
            self._run_end = 0
            numba.set_num_threads(previous)

    @property
    def writes_output(self) -> bool:
        """Whether this process writes files and the screen: rank 0 of several, or the one."""
        return self.comm is None or self.comm.Get_rank() == 0

    def _start_outputs(self) -> None:
        if self.domain is None:
            for out in list(self.outputs.values()):
                out.start_run(self)
            return
        self._write_outputs(list(self.outputs.values()), "start_run")

    def _write_outputs(self, outputs: list, what: str) -> None:
        """Over MPI: a per-rank dump (``%`` in its name) writes this rank's particles; rank 0
        writes the others from every particle (``Domain.global_view``)."""
        own = [out for out in outputs if getattr(out, "per_rank", False)]
        for out in own:
            getattr(out, what)(self)
        gathered = [out for out in outputs if not getattr(out, "per_rank", False)]
        if gathered:
            with self.domain.global_view(self):
                for out in gathered if self.writes_output else ():
                    getattr(out, what)(self)

    def _forces_complete(self) -> None:
        """Over MPI, the ghost forces of the last force computation added to their owners'."""
        if self.domain is not None:
            self.domain.finish_reverse()

    def _make_pending_kick(self) -> None:
        self._forces_complete()
        if self.kick_pending:
            self.kick_pending = False
            for hook in self._hooks("final_integrate"):
                hook(self)

    def add_output(self, output_id: str, output) -> None:
        """A dump or thermo output: ``start_run``/``write``/``end_run``/``close``, ``every``."""
        if output_id in self.outputs:
            self.remove_output(output_id)
        if self.comm is not None and hasattr(output, "rank"):
            output.rank = self.comm.Get_rank()
        self.outputs[output_id] = output
        self._next_output = None

    def remove_output(self, output_id: str) -> None:
        """``undump ID``: close and remove a dump (or the thermo output)."""
        if output_id not in self.outputs:
            raise unknown("dump ID", output_id, self.outputs)
        self.outputs.pop(output_id).close()
        self._next_output = None

    def reset_timestep(self, step: int) -> None:
        """``reset_timestep N``: the step counter becomes N; fixes shift their schedules."""
        if int(step) < 0:
            raise InputError(f"reset_timestep needs N >= 0, got {step}", command="reset_timestep")
        old, self.step = self.step, int(step)
        for fix in self.fixes.values():
            fix.reset_timestep(self, old, self.step)
        self._hook_cache.clear()
        self._next_output = None

    # -- resuming without recomputing (io/resume.py) ------------------------------------
    def resume_fingerprint(self) -> str:
        """What a restart stores so that the next run may go on from its forces: the
        fingerprint they were computed with, '' when the particles changed since (a ``set`` or
        ``create_atoms`` after the last run means the next run recomputes them)."""
        point = self._resume
        return point.fingerprint if point is not None and point.particles_unchanged(self) else ""

    def resume_from(self, fingerprint: str) -> None:
        """The forces and list just read from a restart were computed with ``fingerprint``
        ('': they must be recomputed) for the particles as they are now."""
        self._resume = ResumePoint.now(self, fingerprint) if fingerprint else None


    def _setup(self) -> None:
        if self.box is None:
            raise InputError("create the box before running", command="run")
        s = self.state
        if self.pair is not None:
            self.pair.setup(self)
        self._hook_cache.clear()
        self._next_output = None
        for fix in self.fixes.values():
            fix.setup(self)
        fuse_primitive_walls(self.fixes.values())
        # a new model combination: its wall kernels compile in a second process meanwhile
        requests = [r for fix in self.fixes.values() if hasattr(fix, "precompile_requests")
                    for r in fix.precompile_requests(self)]
        if self.pair is not None and any(getattr(c, "reads_contact_table", False)
                                         for c in self.computes.values()):
            requests += self.pair.precompile_requests(self)
        precompile.compile_ahead(requests)
        self.step_plan = plan_step(self)
        # kernels every run with steps calls (the drift and kick, the end-of-run state check
        # and contact count) are loaded here, in the set-up, as LAMMPS sets up before its loop
        if self.step_plan.integrator is not None:
            self.step_plan.integrator.warm_up(self)
        nl = self.neighbor
        kernels.warm(kernels.first_bad, (s.x, s.v, s.omega, self.box.lo, self.box.hi,
                                         self.box.fixed))
        kernels.warm(contact_counts, (s.x, s.radius, nl.start, nl.j, nl.image, nl.shifts,
                                      nl.hist))
        # and the history carry of a rebuild that kept the rows (not the set-up build's)
        kernels.warm(carry.kept_count, (nl.start, nl.hist))
        kernels.warm(carry.restore_in_place, (nl.start, nl.j, nl.hist, nl.start, nl.j, nl.flip,
                                              nl.hist))
        # a shrink-wrapped box follows the particles at rebuilds, as LAMMPS re-wraps when it
        # re-neighbours: there the absolute displacement must trigger them
        self.neighbor.relative = (self.neighbor.relative_check
                                  and not self.box.shrink_wrapped.any() and not any(
            getattr(f, "needs_absolute_displacement", False) for f in self.fixes.values()))
        if not self.check_mode:     # ``jkrdem check`` goes on past a failed ``set`` line
            self._check_fits_box(s.radius)
            self._check_image_range()
        self._particles_changed()
        if self.comm is not None and not self.check_mode:
            self._distribute()
        # nothing changed since the last step (or the restart file): go on from its forces,
        # so that ``run N; run N`` equals ``run 2N`` bit for bit
        if self.domain is not None:
            self.domain.rebuild(self, drop_lost=True)
            self._warn_deep_overlaps()
            self._compute_forces(update=False)
        elif self._resume is None or not self._resume.holds(self):
            self.neighbor.build(self.state, self.box, self.threads_now, drop_lost=True)
            self._warn_deep_overlaps()
            self._compute_forces(update=False)
        for fix in list(self.fixes.values()):
            if self.domain is not None and fix.reads_global_state:
                with self.domain.global_view(self):
                    fix.setup_end(self)
            else:
                fix.setup_end(self)
        self._report_pending = s.n == 0     # reported when insertion brings the first ones
        report.report_setup(self)
        for text in self.materials.warnings:        # soft_particles yes below the E limit
            self.warn(text)
        for name in self.materials.unused():
            self.warn(f"material property '{name}' is defined but no model uses it")

    def _distribute(self) -> None:
        """A run over MPI ranks starts: each rank keeps the particles of its brick."""
        from .domain.domain import Domain
        if self.domain is None or self.domain.processors != self.processors:
            self.domain = Domain(self.comm, self.processors)
        # each rank's drift tests its own displacements by |u|max alone; the box of all
        # displacements is reduced over the ranks (Domain.needs_rebuild)
        self.domain.relative = self.neighbor.relative
        self.neighbor.relative = False
        self.domain.start_run(self)
        self._layout_seen = self.state.layout_version

    def balance(self, axes: str, thresh: float = 1.0, uniform: bool = False,
                weight: tuple[str, float] | None = None) -> None:
        """``balance``: move the cuts between MPI subdomains along ``axes`` so that each slab
        holds the same number of particles (``uniform``: equal slabs again); nothing when the
        imbalance (largest count / mean) is already within ``thresh`` (domain/balance.py)."""
        from .domain.balance import balance_now
        balance_now(self, axes, thresh, uniform, weight)

    def _warn_deep_overlaps(self) -> None:
        """One warning when particles start far inside each other (or at one point): the run
        would turn the overlap into a burst of kinetic energy."""
        nl = self.neighbor
        s = self.state
        deep, largest, same = start_overlaps(s.x, s.radius, nl.start, nl.j, nl.image, nl.shifts)
        if same:
            self.warn(f"{same} pairs of particles have their centres at one point (created "
                      "twice?); they exert no force on each other")
        if deep:
            self.warn(f"{deep} pairs start overlapping by more than {DEEP_OVERLAP:.0%} of the "
                      f"smaller radius, the largest {largest:.0%}: the run starts with their "
                      "elastic energy (insert them apart, or let them relax with a small time "
                      "step)")

    def _particles_changed(self) -> None:
        """Particles were added or removed (insertion) or the run starts: the neighbour reach
        follows the largest radius, and the start-up report waits for the first particles."""
        s = self.state
        self._layout_seen = s.layout_version
        r_max = float(s.radius.max()) if s.n else 0.0
        self.neighbor.reach = self.pair.reach(r_max) if self.pair is not None else 0.0
        if s.n and self._report_pending:
            self._report_pending = False
            report.report_setup(self)

    def _compute_forces(self, update: bool) -> None:
        s = self.state
        if self.domain is not None and self.pair is not None:
            self.pair.compute(self, update, self.domain.view)
            self.domain.reverse()
        elif self.pair is not None and s.n:
            self.pair.compute(self, update)
        else:
            s.f[:] = 0.0
            s.torque[:] = 0.0
        # the set-up forces (update False) also need the parts the step plan moved into the
        # integrator (fused gravity): there every fix's post_force is called
        hooks = (self._hooks("post_force") if update else
                 [f.post_force for f in sorted(self.fixes.values(), key=lambda f: f.acts_last)
                  if type(f).post_force is not Fix.post_force])
        domain = self.domain
        if domain is not None and domain.reverse_pending and not (
                update and all(adds_force_only(hook.__self__) for hook in hooks)):
            domain.finish_reverse()     # a fix reads or overwrites the whole force
        for hook in hooks:
            hook(self, update)

    def _hooks(self, name: str) -> list:
        """The fixes' ``name`` methods to call in this step, in fix order (``Fix.acts_last``
        ones after the others): base-class no-ops
        and fixes idle in it for this run (``Fix.idle_in``) are left out, and a fix on a
        schedule (``Fix.next_due``) is called only when due. Listed once (``add_fix``,
        ``unfix``, set-up and ``reset_timestep`` start again), so a step does no Python work
        for fixes that have nothing to do in it."""
        entry = self._hook_cache.get(name)
        if entry is None:
            base = getattr(Fix, name)
            fixes = sorted((f for f in self.fixes.values()
                            if getattr(type(f), name) is not base and not f.idle_in(name, self)),
                           key=lambda f: f.acts_last)
            every_step = [f for f in fixes if f.next_due(name, self) is None]
            entry = self._hook_cache[name] = [
                [getattr(f, name) for f in every_step], [getattr(f, name) for f in fixes],
                [f for f in fixes if f not in every_step], None]
        always, everything, scheduled, due = entry
        if not scheduled:
            return always
        if due is None:
            due = entry[3] = min(f.next_due(name, self) for f in scheduled)
        if self.step < due:
            return always
        entry[3] = None           # ask the scheduled fixes again after they acted
        return everything

    def advance(self) -> None:
        """One time step of a run that ``run`` (or a progress driver) has set up."""
        if self._advisor is not None and self.step % 64 == 0:
            advice = self._advisor.poll()
            if advice is not None and advice != self.threads_now:
                numba.set_num_threads(advice)
                self.threads_now = advice
        self.moved_hint = self.bad_hint = self.moved_stats = None
        domain = self.domain
        starts = self._hooks("initial_integrate")
        if domain is not None and domain.reverse_pending and (
                len(starts) != 1 or starts[0].__self__ is not self.step_plan.integrator):
            domain.finish_reverse()     # only the step plan's drift waits for the ghost forces
        for hook in starts:
            hook(self)
        for hook in self._hooks("pre_exchange"):
            if domain is not None and hook.__self__.needs_all_particles(self):
                with domain.replicated(self):
                    hook(self)
            else:
                hook(self)
        if self.state.layout_version != self._layout_seen:
            self._particles_changed()
        if domain is not None:
            if domain.needs_rebuild(self):
                domain.rebuild(self)
            else:
                domain.forward()
        elif self.neighbor.needs_rebuild(self.state, self.moved_hint):
            try:
                self.neighbor.build(self.state, self.box, self.threads_now)
            except SimulationError as exc:
                if exc.step is not None:
                    raise
                # the list is built for the step being computed, as _check_state names it
                raise SimulationError(f"step {self.step + 1}: {exc.message}",
                                      step=self.step + 1) from None
        self._compute_forces(update=True)
        finals = self._hooks("final_integrate")
        if not self.step_plan.defer_kick:
            self._forces_complete()
            for hook in finals:
                hook(self)
        self.step += 1
        self.time += self.dt
        ends = self._hooks("end_of_step")
        if self.step_plan.defer_kick:
            # the kick waits for the next drift unless something looks at this step's end;
            # over MPI the ghost forces wait with it (NVESphere.initial_integrate)
            if ends or self.step >= self._run_end or self.step >= self._output_step():
                self._forces_complete()
                for hook in finals:
                    hook(self)
            else:
                self.kick_pending = True
        for hook in ends:
            if domain is not None and hook.__self__.reads_global_state:
                with domain.global_view(self):
                    hook(self)
            else:
                hook(self)
        self._check_state()
        if self.step >= self._output_step():
            self._next_output = None
            due = [out for out in self.outputs.values() if self.step % out.every == 0]
            if domain is None:
                for out in due:
                    out.write(self)
            else:
                self._write_outputs(due, "write")

    def _output_step(self) -> int:
        """The next step at which some dump or thermo output writes."""
        if self._next_output is None:
            self._next_output = min((self.step + (-self.step) % out.every
                                     for out in self.outputs.values()), default=_NO_OUTPUT)
        return self._next_output

    def _check_state(self) -> None:
        s = self.state
        box = self.box
        if self.bad_hint == 0:
            return      # the drift checked every particle
        i, why = kernels.first_bad(s.x, s.v, s.omega, box.lo, box.hi, box.fixed)
        if i < 0:
            return
        pid = int(s.id[i])
        cause = report.likely_cause(self)
        if why == 1:
            msg = (f"step {self.step}: particle {pid} has a non-finite position or velocity "
                   f"(NaN/inf); likely cause: {cause}")
        else:
            ax = int(np.flatnonzero(box.fixed & ((s.x[i] < box.lo) | (s.x[i] > box.hi)))[0])
            msg = (f"step {self.step}: particle {pid} left the fixed boundary along "
                   f"{'xyz'[ax]} ({'xyz'[ax]} = {s.x[i, ax]:.6g}, box {box.lo[ax]:.6g} to "
                   f"{box.hi[ax]:.6g}); likely cause: {cause}, or no wall keeps the particles "
                   "inside")
        raise SimulationError(msg, step=self.step, particle_id=pid)

    # -- reading results ------------------------------------------------------------------
    def rayleigh_time(self) -> float:
        """Rayleigh time of the smallest particle (docs/spec.md §9)."""
        from .contact.summary import smallest_rayleigh_time
        return smallest_rayleigh_time(self.state, self.materials, self.ntypes)

    def extract(self, name: str) -> np.ndarray:
        """Copy of a per-particle array ordered by particle id (LAMMPS-module convention)."""
        if name not in EXTRACTABLE:
            raise unknown("per-particle quantity", name, EXTRACTABLE)
        return self.state.by_id(name)

    def delete_particles(self, rows, compress: bool = True) -> int:
        """Delete the particles at ``rows`` (``delete_atoms``): their contacts and bonds end,
        the survivors keep theirs, their groups and per-atom data; ``compress``: ids become
        1..N in the order of the old ids (LAMMPS's default). Returns how many were deleted."""
        s = self.state
        rows = np.unique(np.asarray(rows, dtype=np.int64))
        if rows.size and (rows[0] < 0 or rows[-1] >= s.n):
            raise InputError(f"particle rows must be within 0..{s.n - 1}")
        self.neighbor.forget(s.id[rows])
        if self.domain is not None and self.domain.view is not None:
            self.domain.forget(s.id[rows])      # other ranks hold their contacts too
        s.remove(rows)
        if compress:
            old_ids = s.renumber()
            self.neighbor.renumbered(old_ids)
            for fix in list(self.fixes.values()):
                fix.particles_renumbered(self, old_ids)
        return int(rows.size)

    def contact_stats(self) -> dict:
        """Contacts of the current list: count, mean coordination, contacts in the JKR neck
        (over MPI during a run: the ranks' totals, as ``Domain.global_view`` counted them for
        the outputs; no per-particle counts)."""
        s = self.state
        nl = self.neighbor
        domain = self.domain
        if domain is not None and domain.view is not None:     # in a run over MPI ranks
            return domain.contact_totals(self)
        if not nl.describes(s):     # particles added or removed since the list was built
            return {"contacts": 0, "coordination": 0.0, "neck_contacts": 0,
                    "per_particle": np.zeros(s.n, dtype=np.int64)}
        per, neck = contact_counts(s.x, s.radius, nl.start, nl.j, nl.image, nl.shifts, nl.hist)
        total = int(per.sum() // 2)
        return {"contacts": total, "coordination": float(per.mean()) if s.n else 0.0,
                "neck_contacts": int(neck), "per_particle": per}
