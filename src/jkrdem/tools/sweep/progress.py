"""Progress of a sweep: on a terminal a rich display (the whole sweep with its ETA, and one
bar per running run, read from the ``progress:`` lines its child process prints), otherwise
one line per finished run with the overall ETA; ``quiet`` says nothing."""
from __future__ import annotations

import re
import sys
import time
from pathlib import Path

from .runner import SCREEN

_PERCENT = re.compile(r"script (\d+)%|\((\d+)% of this run")


def _duration(seconds: float) -> str:
    if seconds != seconds or seconds == float("inf"):
        return "?"
    seconds = int(round(seconds))
    return f"{seconds} s" if seconds < 120 else f"{seconds // 60} min {seconds % 60:02d} s"


def run_percent(run_dir: Path) -> int | None:
    """How far a running run is, from the last progress line of its screen output."""
    try:
        with open(Path(run_dir) / SCREEN, "rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - 4096))
            tail = f.read().decode(errors="replace")
    except OSError:
        return None
    hits = _PERCENT.findall(tail)
    if not hits:
        return 0
    script, run = hits[-1]
    return int(script or run)


def summary(record: dict) -> str:
    if record.get("status") != "ok":
        return f"{record.get('status')}: {record.get('error', '')[:160]}"
    values = ", ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}"
                       for k, v in list(record.get("results", {}).items())[:4])
    return f"ok in {record.get('wall_s', 0):.1f} s" + (f" ({values})" if values else "")


class Progress:
    def __init__(self, quiet: bool = False, label: str = "sweep", stream=None):
        self.quiet = quiet
        self.label = label
        self.stream = stream or sys.stderr
        self.tty = not quiet and self.stream.isatty()
        self._live = None

    def start(self, total: int, todo: list[tuple[str, Path]]) -> None:
        self.total, self.skipped = total, total - len(todo)
        self.todo = dict(todo)
        self.done = 0
        self._gone: set[str] = set()
        self.t0 = time.time()
        if self.quiet:
            return
        if self.skipped:
            self._say(f"{self.label}: {self.skipped} of {total} runs finished before "
                      "(resumed), not run again")
        if self.tty and todo:
            from rich.console import Console
            from rich.progress import (BarColumn, Progress as Bars, TextColumn,
                                       TimeElapsedColumn, TimeRemainingColumn)
            self._live = Bars(TextColumn("{task.description}"), BarColumn(),
                              TextColumn("{task.completed:.0f}/{task.total:.0f}"),
                              TimeElapsedColumn(), TimeRemainingColumn(), transient=False,
                              console=Console(file=self.stream))
            self._overall = self._live.add_task(f"{self.label} ({len(todo)} runs)",
                                                total=len(todo))
            self._bars: dict[str, int] = {}
            self._live.start()

    def _say(self, text: str) -> None:
        if self._live is not None:
            self._live.console.print(text, markup=False, highlight=False)
        else:
            print(text, file=self.stream, flush=True)

    def eta(self) -> float:
        left = len(self.todo) - self.done
        return (time.time() - self.t0) / self.done * left if self.done else float("nan")

    def finished(self, name: str, record: dict) -> None:
        self.done += 1
        self._gone.add(name)
        if self.quiet:
            return
        left = len(self.todo) - self.done
        tail = f"; {left} left, ETA {_duration(self.eta())}" if left else ""
        self._say(f"{self.label}: [{self.done}/{len(self.todo)}] {name}: {summary(record)}{tail}")
        if self._live is not None:
            self._live.update(self._overall, completed=self.done)
            bar = self._bars.pop(name, None)
            if bar is not None:
                self._live.remove_task(bar)

    def tick(self) -> None:
        """Per-run bars for the runs that have started (their screen file exists)."""
        if self._live is None:
            return
        for name, run_dir in self.todo.items():
            percent = run_percent(run_dir)
            if percent is None or name in self._gone:
                continue
            if name not in self._bars:
                self._bars[name] = self._live.add_task(f"  {name}", total=100)
            self._live.update(self._bars[name], completed=percent)

    def close(self) -> None:
        if self._live is not None:
            self._live.stop()
            self._live = None
        if not self.quiet and self.todo:
            runs = f"{self.done} run{'s' * (self.done != 1)}"
            self._say(f"{self.label}: {runs} in {_duration(time.time() - self.t0)}")
