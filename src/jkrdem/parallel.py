"""How many threads to use: the cores that are actually free.

numba's OpenMP layer is the fastest on an idle machine, but its fork-join barrier (three per
step) waits for any thread the OS has descheduled: with one of two cores busy elsewhere, two
threads ran at 0.4x of one thread in our measurements. So unless the user fixes the count,
jkrdem samples /proc/stat — all CPU time minus its own — and runs on the cores others leave free,
re-checking every couple of seconds during a run.
"""
from __future__ import annotations

import os
import time

_BUSY_FIELDS = slice(1, 9)      # user nice system idle iowait irq softirq steal: idle excluded below


def _cpu_jiffies() -> tuple[int, int]:
    """(busy jiffies of all CPUs, busy jiffies of this process)."""
    with open("/proc/stat") as fh:
        fields = [int(v) for v in fh.readline().split()[1:9]]
    busy = sum(fields) - fields[3] - fields[4]          # minus idle and iowait
    with open("/proc/self/stat") as fh:
        own = fh.read().rsplit(")", 1)[1].split()
    return busy, int(own[11]) + int(own[12])            # utime + stime


class ThreadAdvisor:
    """Suggests a thread count from the CPU time other processes used since the last sample."""

    def __init__(self, max_threads: int, interval: float = 2.0):
        self.max_threads = max(1, max_threads)
        self.interval = interval
        self.available = self._readable()
        self._last = None

    @staticmethod
    def _readable() -> bool:
        try:
            _cpu_jiffies()
            return True
        except (OSError, ValueError, IndexError):
            return False

    def start(self, settle: float = 0.03) -> int:
        """First advice of a run: a short sample while this process is idle."""
        if not self.available:
            return self.max_threads
        self._last = (time.monotonic(), *_cpu_jiffies())
        time.sleep(settle)
        return self._advise(force=True)

    def poll(self) -> int | None:
        """New advice if ``interval`` seconds passed since the last one, else None."""
        if not self.available or self._last is None:
            return None
        if time.monotonic() - self._last[0] < self.interval:
            return None
        return self._advise(force=False)

    def _advise(self, force: bool) -> int:
        now = time.monotonic()
        busy, own = _cpu_jiffies()
        t0, busy0, own0 = self._last
        self._last = (now, busy, own)
        ticks = os.sysconf("SC_CLK_TCK") * (now - t0)
        if ticks <= 0:
            return self.max_threads
        others = max(0.0, (busy - busy0) - (own - own0)) / ticks     # cores' worth used by others
        free = int(round(self.max_threads - others))
        return max(1, min(self.max_threads, free))
