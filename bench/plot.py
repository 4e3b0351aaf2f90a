"""Turn bench/results/*.json into the table and plot of docs/performance.md.

    python bench/plot.py bench/results/beds.json [bench/results/scaling.json ...]
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def table(results: list[dict]) -> str:
    rows = ["| workload | N | threads / ranks | jkrdem p-steps/s | LAMMPS p-steps/s | ratio min | "
            "ratio median | ratio max | peak RSS jkrdem / LAMMPS per rank (MB) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for res in results:
        for b in res.get("beds", []):
            rows.append(f"| {b['workload']} | {b['size']} | {b['threads']} | "
                        f"{b['jkrdem_pps_median']:.3g} | {b['lammps_pps_median']:.3g} | "
                        f"{b['ratio_min']:.2f} | **{b['ratio_median']:.2f}** | {b['ratio_max']:.2f} | "
                        f"{b['jkrdem_rss_mb']:.0f} / {b['lammps_rss_mb']:.0f} |")
        for p in res.get("pour", []):
            jk = sorted(r["jkrdem"]["pps"] for r in p["pairs"])[len(p["pairs"]) // 2]
            lm = sorted(r["lammps"]["pps"] for r in p["pairs"])[len(p["pairs"]) // 2]
            rows.append(f"| pour | 20k | {p['threads']} | {jk:.3g} | {lm:.3g} | "
                        f"{p['ratio_min']:.2f} | **{p['ratio_median']:.2f}** | {p['ratio_max']:.2f} | |")
        for name in ("intruder", "psd", "small"):
            for w in res.get(name, []):
                against = w.get("ratio_against", "bin")
                label = name if against == "bin" else f"{name} (vs LAMMPS {against})"
                rows.append(f"| {label} | {w['n']} | {w['threads']} | {w['jkrdem_pps_median']:.3g} | "
                            f"{w[f'lammps_{against}_pps_median']:.3g} | {w['ratio_min']:.2f} | "
                            f"**{w['ratio_median']:.2f}** | {w['ratio_max']:.2f} | "
                            f"{w['jkrdem_rss_mb']:.0f} / {w[f'lammps_{against}_rss_mb']:.0f} |")
    return "\n".join(rows)


def plot(results: list[dict], out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    beds = [b for res in results for b in res.get("beds", [])]
    scaling = [s for res in results for s in res.get("scaling", [])]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    sizes = {"10k": 1e4, "100k": 1e5}
    for workload, marker in (("jkr-bed", "o"), ("hertz-bed", "s")):
        for threads, color in ((1, "tab:blue"), (2, "tab:orange")):
            pts = sorted((sizes[b["size"]], b) for b in beds
                         if b["workload"] == workload and b["threads"] == threads)
            if not pts:
                continue
            n = [p[0] for p in pts]
            axes[0].plot(n, [p[1]["jkrdem_pps_median"] for p in pts], marker=marker, color=color,
                         label=f"jkrdem {workload} {threads} thr")
            axes[0].plot(n, [p[1]["lammps_pps_median"] for p in pts], marker=marker, color=color,
                         ls="--", mfc="none", label=f"LAMMPS {workload} {threads} rank(s)")
            axes[1].errorbar(n, [p[1]["ratio_median"] for p in pts],
                             yerr=[[p[1]["ratio_median"] - p[1]["ratio_min"] for p in pts],
                                   [p[1]["ratio_max"] - p[1]["ratio_median"] for p in pts]],
                             marker=marker, color=color, capsize=3, label=f"{workload} {threads}")
    if scaling:
        axes[0].plot([s["n"] for s in scaling], [s["pps"] for s in scaling], "k^-",
                     label="jkrdem jkr-bed 1 thr (scaling run)")
    axes[0].set(xscale="log", xlabel="particles", ylabel="particle-steps / s",
                title="throughput")
    axes[1].axhline(1.0, color="grey", lw=0.8)
    axes[1].set(xscale="log", xlabel="particles", ylabel="jkrdem / LAMMPS",
                title="paired ratio (median, min–max)")
    for ax in axes:
        ax.legend(fontsize=7)
    machine = results[0].get("machine", {})
    fig.suptitle(f"{machine.get('cpu', '')}, {machine.get('cores', '?')} cores, commit "
                 f"{machine.get('commit', '?')}, {machine.get('date', '')}", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(paths: list[str]) -> None:
    results = [json.loads(Path(p).read_text()) for p in paths]
    print(table(results))
    out = DOCS / "performance.png"
    plot(results, out)
    print(f"plot written to {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
