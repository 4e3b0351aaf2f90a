"""The sweep's table, rebuilt from the runs' result.json files: results.csv, results.parquet
(when pyarrow is installed) and results.png (when matplotlib is), each written atomically."""
from __future__ import annotations

import csv
import io
import math
import os
from pathlib import Path

from ...io.atomic import atomic_path, atomic_write
from .grid import Case

FIXED = ("status", "error", "attempts", "seconds", "log")


def table(cases: list[Case], outcomes: dict[str, dict], out: Path,
          result_names: list[str] | None = None) -> tuple[list[str], list[dict]]:
    """The columns and rows: the variables, the results, then status, error, attempts,
    seconds and the run's log path (relative to ``out``)."""
    names = list(cases[0].variables) if cases else []
    results = list(result_names or [])
    if not results:                   # the script's own variables: the union over the runs
        for case in cases:
            for key in outcomes.get(case.name, {}).get("results", {}):
                if key not in results and key not in names:
                    results.append(key)
    rows = []
    for case in cases:
        rec = outcomes.get(case.name, {})
        row = {n: _number(v) for n, v in case.variables.items()}
        for key in results:
            row[key] = rec.get("results", {}).get(key, math.nan)
        row.update(status=rec.get("status", "missing"), error=rec.get("error", ""),
                   attempts=rec.get("attempts") or rec.get("attempt", 0),
                   seconds=rec.get("seconds", math.nan),
                   log=os.path.join("runs", case.name, "log.jkrdem"))
        rows.append(row)
    return names + results + list(FIXED), rows


def _number(text: str):
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def write_csv(path: Path, columns: list[str], rows: list[dict]) -> None:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    atomic_write(str(path), buf.getvalue().encode())


def write_parquet(path: Path, columns: list[str], rows: list[dict]) -> bool:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return False
    data = {c: [r[c] for r in rows] for c in columns}
    for c, values in data.items():      # mixed number/text columns are stored as text
        if len({type(v) for v in values}) > 1:
            data[c] = [str(v) for v in values]
    with atomic_path(path) as tmp:
        pq.write_table(pa.table(data), tmp)
    return True


def write_plot(path: Path, names: list[str], results: list[str], rows: list[dict]) -> bool:
    """Each result against the first variable, one line per combination of the others;
    failed runs are left out (a gap in the line)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    numeric = [r for r in results if any(isinstance(row[r], float) and math.isfinite(row[r])
                                         for row in rows)]
    if not names or not numeric:
        return False
    x, others = names[0], names[1:]
    fig, axes = plt.subplots(len(numeric), 1, figsize=(6.4, 2.2 + 2.4 * len(numeric)),
                             squeeze=False)
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault(tuple(row[o] for o in others), []).append(row)
    for ax, result in zip(axes[:, 0], numeric):
        for key, members in groups.items():
            ok = [m for m in members if m["status"] == "ok"]
            label = ", ".join(f"{o}={v:g}" if isinstance(v, float) else f"{o}={v}"
                              for o, v in zip(others, key)) or None
            ax.plot([m[x] for m in ok], [m[result] for m in ok], "o-", label=label)
            bad = [m for m in members if m["status"] != "ok"]
            for m in bad:
                ax.axvline(m[x], color="red", alpha=0.3, lw=1)
        ax.set_xlabel(x)
        ax.set_ylabel(result)
        ax.grid(alpha=0.3)
        if others:
            ax.legend(fontsize=8)
    axes[0, 0].set_title(f"sweep: {len(rows)} runs ({sum(r['status'] == 'ok' for r in rows)} ok;"
                         " red lines: failed runs)", fontsize=10)
    fig.tight_layout()
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=110, format="png")
    finally:
        plt.close(fig)
    return True
