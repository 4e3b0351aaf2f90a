"""Plot the pull-off curve of in.pulloff (from log.jkrdem) against JKR theory.

    python examples/pulloff/plot.py [log.jkrdem]     -> pulloff.png
"""
import math
import sys

import numpy as np

E, NU, GAMMA, R = 1e7, 0.25, 0.05, 0.5e-3          # as in in.pulloff; R* = r/2
ES = E / (2 * (1 - NU ** 2))
W = 2 * GAMMA


def thermo_rows(path):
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


def theory():
    a0 = (9 * math.pi * W * R ** 2 / (2 * ES)) ** (1 / 3)
    a = np.linspace(6 ** (-2 / 3), 1.25, 400) * a0       # the range the script sweeps
    delta = a ** 2 / R - np.sqrt(2 * math.pi * W * a / ES)
    force = 4 * ES * a ** 3 / (3 * R) - np.sqrt(8 * math.pi * W * ES * a ** 3)
    return -delta, force                              # separation = −overlap


def main():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows, columns = thermo_rows(sys.argv[1] if len(sys.argv) > 1 else "log.jkrdem")
    sep, force = rows[:, 1], rows[:, 2]
    fc = 1.5 * math.pi * W * R
    s_th, f_th = theory()
    plt.plot(s_th * 1e6, f_th / fc, "k-", lw=1, label="JKR theory")
    # the puller sits on +x of the anchor: its fx is the pair force, positive = repulsive
    plt.plot(sep * 1e6, force / fc, "o", ms=2, label="jkrdem")
    plt.xlabel("separation (µm)")
    plt.ylabel("F / F_c")
    plt.legend()
    plt.savefig("pulloff.png", dpi=120)
    print(f"largest tension {-force.min() / fc:.4f} F_c -> pulloff.png")


if __name__ == "__main__":
    main()
