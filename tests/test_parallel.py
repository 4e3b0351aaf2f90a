"""The parallel path (several force buffers, threads > 1) computes what the serial path does."""
import numba
import numpy as np
import pytest

import jkrdem
from helpers import make_sim


def _bed(threads: int, steps: int):
    sim = make_sim("model jkr/general tangential history", boundary=("p", "p", "f"),
                   lo=(0, 0, 0), hi=(0.0264, 0.0264, 0.03))
    g = (np.stack(np.meshgrid(np.arange(12), np.arange(12), np.arange(4), indexing="ij"), -1)
         .reshape(-1, 3) + 0.5) * 2.2e-3
    rng = np.random.default_rng(3)
    sim.add_particles(g + rng.uniform(-1e-4, 1e-4, g.shape), radius=1e-3, density=2500.0,
                      v=rng.normal(0, 0.05, g.shape))
    sim.add_fix(jkrdem.PlaneWall("floor", "model jkr/general", "zplane", 0.0, 1))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", 9.81))
    sim.threads = threads
    sim.dt = 1e-5
    sim.run(steps)
    return sim


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 cores")
def test_two_threads_match_one():
    one, two = _bed(1, 300), _bed(2, 300)
    assert two.pair.chunks == 2 and one.pair.chunks == 1
    assert two.pair._side_j.shape[1] > 0             # pairs cross the chunk border
    assert one.contact_stats()["contacts"] > 50        # a real contact network formed
    # forces are summed in another order with two chunks: round-off only, amplified a little
    # by 300 steps of contacts
    for name in ("x", "v", "omega"):
        a, b = one.extract(name), two.extract(name)
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(a)), name


def test_thread_advisor_leaves_busy_cores_alone(monkeypatch):
    """Fake /proc readings: another process using one core's worth of CPU time → 1 thread;
    nobody else → all threads."""
    from jkrdem import parallel
    clock = {"t": 0.0}
    ticks = parallel.os.sysconf("SC_CLK_TCK")
    readings = iter([(0, 0),                             # the constructor's readability probe
                     (0, 0), (ticks * 1.0, 0),           # start(): others used 1 core for 1 s
                     (ticks * 3.0, ticks * 1.0)])        # poll(): over 2 s, 1 s ours, 1 s others
    monkeypatch.setattr(parallel, "_cpu_jiffies", lambda: next(readings))
    monkeypatch.setattr(parallel.time, "monotonic", lambda: clock["t"])
    monkeypatch.setattr(parallel.time, "sleep", lambda s: clock.__setitem__("t", clock["t"] + 1.0))
    adv = parallel.ThreadAdvisor(2, interval=2.0)
    assert adv.start() == 1
    clock["t"] += 1.0
    assert adv.poll() is None            # too soon
    clock["t"] += 1.0
    assert adv.poll() == 2               # others used half a core: 1.5 cores free → 2 threads
