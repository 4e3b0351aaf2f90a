"""Runs one MPI test case on however many ranks it was started with and writes, from rank 0,
the particles by id (``OUT.npz``): ``mpiexec -n 2 python mpi_cases.py CASE OUT``.
tests/domain/test_mpi.py compares the files of 1 and 2 ranks."""
from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "bench"))
sys.path.insert(0, str(REPO / "tests"))

import jkrdem  # noqa: E402
from jkrdem.integrate.fixes import Fix  # noqa: E402

STEPS = 200


class PullApart(Fix):
    """±F along x on particles 1 and 2, ramped up over ``ramp`` steps: a JKR pair under a
    tension above 0.9 F_c rests in its neck (δ < 0)."""

    def __init__(self, force: float, ramp: int):
        super().__init__("pull")
        self.force, self.ramp = force, ramp

    def post_force(self, sim, update):
        s = sim.state
        f = self.force * min(1.0, sim.step / self.ramp)
        for pid, sign in ((1, -1.0), (2, 1.0)):
            s.f[np.flatnonzero(s.id == pid), 0] += sign * f


class Reductions(Fix):
    """Evaluates group functions and compute reduce every step, as a fix's variable would
    (``fix wall/reflect ... v_name``): over MPI, in the run, from each rank's own particles."""
    CALLS = ("count(all)", "mass(all)", "ke(all)", "xcm(all,z)", "vcm(all,x)", "fcm(all,z)",
             "gyration(all)", "bound(all,zmax)", "bound(all,xmin)", "count(all,low)")

    def __init__(self):
        super().__init__("reductions")
        self.values = []

    def end_of_step(self, sim):
        from jkrdem.script import group_functions
        row = [group_functions.evaluate(sim, call) for call in self.CALLS]
        row += [sim.computes[c].compute_scalar(sim) for c in ("zmax", "vxave", "fzsum")]
        self.values.append(row)


def bed(sim_steps=STEPS):
    from workloads import SHIPPED_10K, build
    sim = build(SHIPPED_10K, "jkr", threads=int(os.environ.get("THREADS", 1)))
    rng = np.random.default_rng(1)
    sim.state.v[:] += rng.normal(0.0, 0.05, sim.state.v.shape)
    extra = {}
    balance = os.environ.get("BALANCE")
    if os.environ.get("CLOUD"):
        # a sparse cloud above the bed (no pairs): by weight it counts less than by number
        g = np.stack(np.meshgrid(np.arange(10), np.arange(10), np.arange(4), indexing="ij"),
                     -1).reshape(-1, 3)
        sim.add_particles((g + 0.5) * (4.4e-3, 4.4e-3, 4e-3) + (0, 0, 40e-3), radius=1e-3,
                          density=2500.0)
    if balance == "command":
        sim.command("balance 1.05 shift xyz 10 1.05")
    elif balance == "command-neigh":
        sim.run(0)                      # a list to count the pairs in
        sim.command("balance 1.0 shift z 10 1.0 weight neigh 0.8")
    elif balance == "fix":
        sim.command("fix bal all balance 50 1.05 shift z 10 1.05")
    elif balance == "fix-neigh":
        # at the set-up there is no list yet to weigh by: by count, then by weight at step 50
        sim.command("fix bal all balance 50 1.01 shift z 10 1.01 weight neigh 0.8")
    if os.environ.get("REDUCE"):
        sim.command("region low block 0 0.044 0 0.044 0 0.01 units box")
        for line in ("compute zmax all reduce max z", "compute vxave all reduce ave vx",
                     "compute fzsum all reduce sum fz"):
            sim.command(line)
        sim.add_fix(Reductions())
    sim.run(sim_steps)
    if "reductions" in sim.fixes:
        extra["reduced"] = np.array(sim.fixes["reductions"].values)
    if "bal" in sim.fixes:
        extra = {"imbalance": sim.fixes["bal"].imbalance, "balances": sim.fixes["bal"].balances}
    if 2 in sim.processor_cuts:
        extra["cut"] = sim.processor_cuts[2][1]
    return sim, extra


def neck():
    """A JKR pair pulled at 0.97 of its pull-off force, held in the neck (δ ≈ −0.25 δ_c),
    carried along
    a periodic x of 5 mm split in two: the pair is longer than a subdomain, so it straddles a
    boundary all the time and its particles cross one every ~60 steps."""
    from jkrdem.tools.validate.cases._setup import JKR_GENERAL, R, GAMMA, make_sim
    L = 5e-3
    sim = make_sim(JKR_GENERAL, boundary=("p", "f", "f"), lo=(0, -L, -L), hi=(L, L, L),
                   skin=4e-4)
    sim.threads = 1
    sim.processors = (2, 1, 1) if sim.comm is not None else (None, None, None)
    sim.add_particles([[1e-3, 0, 0], [1e-3 + 2 * R - 1e-6, 0, 0]], radius=R, density=2500.0)
    f_c = 3.0 * np.pi * GAMMA * 0.5 * R        # 1.5 π w R*, w = 2γ, R* = R/2
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(PullApart(0.97 * f_c, 2000))
    sim.dt = 5e-6
    sim.run(3000)                   # settles, damped, at the tension's equilibrium in the neck
    x0 = sim.extract("x")[:, 0] + sim.extract("image")[:, 0] * L
    sim.set_velocity(slice(None), (20.0, None, None))
    sim.run(12_600)
    x1 = sim.extract("x")[:, 0] + sim.extract("image")[:, 0] * L
    stats = sim.contact_stats()
    d = sim.extract("x")[1, 0] - sim.extract("x")[0, 0]
    gap = d - L * np.round(d / L) - 2 * R
    return sim, {"crossings": int(np.sum(np.floor((x1 - x0) / (0.5 * L)))),
                 "neck": stats["neck_contacts"], "contacts": stats["contacts"], "gap": gap}


def script(name: str, variables: dict | None = None):
    """A script of tests/domain/scripts through the script front end, in its folder."""
    from jkrdem.script import ScriptRunner
    sim = jkrdem.Simulation(quiet=True)
    sim.threads = 1
    variables = {"examples": str(REPO / "examples"), **(variables or {})}
    runner = ScriptRunner(sim, {k: [str(v)] for k, v in variables.items()})
    os.chdir(os.environ.get("JKRDEM_CASE_DIR", HERE / "scripts"))
    runner.run_file(f"in.{name}")
    extra = {"contacts": sim.contact_stats()["contacts"]}
    if "flow" in sim.fixes:           # massflow/mesh: particles through the outlet, deleted
        extra["deleted"] = sim.fixes["flow"].compute_vector(sim)[5]
    if os.path.exists("print.txt") and sim.writes_output:
        extra["printed"] = np.loadtxt("print.txt", ndmin=2)
        os.remove("print.txt")
    return sim, extra


CASES = {"bed": bed, "neck": neck,
         "agglomerate": lambda: script("agglomerate", {"n": os.environ.get("N", 200),
                                                       "vx": os.environ.get("VX", 3)}),
         "restart_write": lambda: script("restart_write"),
         "restart_read": lambda: script("restart_read"),
         "drum_settle": lambda: script("drum_settle"),
         "drum": lambda: script("drum"),
         "pack": lambda: script("pack"),
         "stream": lambda: script("stream"),
         "outlet": lambda: script("outlet")}


def main() -> None:
    case, out = sys.argv[1], os.path.abspath(sys.argv[2])
    sim, extra = CASES[case]()
    if sim.writes_output:
        s = sim.state
        np.savez(out, ids=sim.extract("id"), x=sim.extract("x"), v=sim.extract("v"),
                 omega=sim.extract("omega"), image=sim.extract("image"),
                 box=np.array([sim.box.lo, sim.box.hi]), step=sim.step,
                 ranks=1 if sim.comm is None else sim.comm.Get_size(), n=s.n,
                 threads=sim.threads_now,
                 **{k: np.asarray(v) for k, v in extra.items()})


if __name__ == "__main__":
    main()
