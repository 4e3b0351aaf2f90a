"""Mass flow rate of in.hopper, from the thermo column c_inhopper (mass above the outlet) in
log.jkrdem.

    python plot.py [log.jkrdem] [--open 0.6]     -> hopper.png, prints the mass flow rate

The outlet opens at ``--open`` seconds (in.hopper: 17143 steps of 3.5e-5 s). The mass flow rate
W(t) = -dm/dt is drawn from centred differences over 0.02 s; the printed rate is the slope of a
straight line fitted to m(t) while the hopper holds between 80% and 20% of the mass it held at
the opening (the steady discharge: after the start-up, before the last particles leave), next to
Beverloo's correlation W = C ρ_b √g (D − k d)^2.5 (C = 0.58, k = 1.5, ρ_b = 0.6 ρ_p) for the
24 mm outlet as a reference (it is made for flat-bottomed silos and cohesionless grains).
"""
from __future__ import annotations

import argparse
import math

import numpy as np

D_OUT, D_P, RHO_P = 0.024, 0.003, 2500.0


def thermo_rows(path):
    """Rows of every thermo block, with the column names of the last header."""
    rows, columns = [], None
    for line in open(path):
        words = line.split()
        if words[:1] == ["Step"]:
            columns = words
            continue
        if columns and len(words) == len(columns):
            try:
                rows.append([float(w) for w in words])
            except ValueError:
                columns = None
    return np.array(rows), columns


def main(argv=None) -> float:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log", nargs="?", default="log.jkrdem")
    ap.add_argument("--open", type=float, default=17143 * 3.5e-5,
                    help="time the outlet opens (s)")
    args = ap.parse_args(argv)
    rows, columns = thermo_rows(args.log)
    t_all, m_all = rows[:, columns.index("Time")], rows[:, columns.index("c_inhopper")]
    _, first = np.unique(t_all, return_index=True)       # runs repeat their first line
    t_all, m_all = t_all[first], m_all[first]
    after = t_all >= args.open - 1e-9
    t, m = t_all[after] - args.open, m_all[after]
    m0 = m[0]
    steady = (m <= 0.8 * m0) & (m >= 0.2 * m0)
    slope, icpt = np.polyfit(t[steady], m[steady], 1)
    rate = -float(slope)
    k = max(1, int(round(0.01 / np.median(np.diff(t)))))    # rows either side: ±0.01 s
    tc = t[k:-k]
    wc = -(m[2 * k:] - m[:-2 * k]) / (t[2 * k:] - t[:-2 * k])
    beverloo = 0.58 * 0.6 * RHO_P * math.sqrt(9.81) * (D_OUT - 1.5 * D_P) ** 2.5

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(t, m * 1e3, "-", label="mass above the outlet")
    ax1.plot(t[steady], (slope * t[steady] + icpt) * 1e3, "r--",
             label=f"fit: {rate * 1e3:.1f} g/s")
    ax1.set_xlabel("time since the outlet opened (s)")
    ax1.set_ylabel("mass in the hopper (g)")
    ax1.legend()
    ax2.plot(tc, wc * 1e3, "-", label="-dm/dt over 0.02 s")
    ax2.axhline(rate * 1e3, color="r", ls="--", label=f"steady {rate * 1e3:.1f} g/s")
    ax2.axhline(beverloo * 1e3, color="0.5", ls=":", label=f"Beverloo {beverloo * 1e3:.0f} g/s")
    if steady.any():
        ax2.axvspan(t[steady].min(), t[steady].max(), color="0.92")
    ax2.set_xlabel("time since the outlet opened (s)")
    ax2.set_ylabel("mass flow rate (g/s)")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig("hopper.png", dpi=120)
    print(f"mass flow rate {rate:.4f} kg/s (fit of {int(steady.sum())} thermo rows from "
          f"{t[steady].min():.2f} to {t[steady].max():.2f} s after opening, {m0 * 1e3:.1f} g at "
          f"the opening; Beverloo {beverloo:.3f} kg/s) -> hopper.png")
    return rate


if __name__ == "__main__":
    main()
