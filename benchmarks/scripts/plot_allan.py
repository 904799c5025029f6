#!/usr/bin/env python3
"""The Allan deviation figure of seanav-allan.

Usage: plot_allan.py DIR   (DIR holds allan.csv and allan_params.csv written by seanav-allan)
Writes DIR/allan.png: log-log Allan deviation of the gyros (left) and accelerometers (right), with
error bars 1/sqrt(2 (M/m - 1)), the fitted -1/2 (white noise N) and +1/2 (rate random walk K)
lines, and the read-off points marked: N at tau = 1 s, K at tau = 3 s, the minimum (0.664 B).
Needs Debian's python3-matplotlib.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_allan.py: {path}: no rows")
    return rows


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) == 2 else 2)
    top = sys.argv[1]
    curve = read(os.path.join(top, "allan.csv"))
    params = {r["axis"]: r for r in read(os.path.join(top, "allan_params.csv"))}
    tau = [float(r["tau_s"]) for r in curve]
    rel = [1.0 / math.sqrt(2.0 * (float(r["clusters"]) - 1.0)) for r in curve]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.5))
    panels = (("gyro", "rad/s", 180.0 / math.pi * 3600.0, "deg/h"), ("accel", "m/s$^2$", 1.0 / 9.80665e-3, "mg"))
    colors = {"x": "tab:red", "y": "tab:green", "z": "tab:blue"}
    for ax, (sensor, unit, conv, conv_unit) in zip(axes, panels):
        key_unit = "rad_s" if sensor == "gyro" else "m_s2"
        for a in "xyz":
            name = f"{sensor}_{a}"
            col = colors[a]
            adev = [float(r[f"adev_{name}_{key_unit}"]) for r in curve]
            if max(adev) <= 0.0:
                continue  # a constant axis has nothing to draw on a log scale
            ax.errorbar(tau, adev, yerr=[v * e for v, e in zip(adev, rel)], fmt="o-", ms=3, lw=1.2, color=col,
                        elinewidth=0.7, capsize=0, label=name)
            p = params[name]
            n, k, b = float(p["N"]), float(p["K"]), float(p["B"])
            n_ok, k_ok, b_ok = p["N_identified"] == "1", p["K_identified"] == "1", p["B_identified"] == "1"
            t_line = sorted(set(tau + [1.0, 3.0]))
            if n > 0:
                ax.plot(t_line, [n / math.sqrt(t) for t in t_line], color=col, lw=0.8, ls="--" if n_ok else ":")
                ax.plot([1.0], [n], marker="s", color=col, mfc="white" if not n_ok else col, ms=7)
            if k > 0:
                t_k = [t for t in t_line if t >= 1.0]  # the +1/2 line only where it can matter
                ax.plot(t_k, [k * math.sqrt(t / 3.0) for t in t_k], color=col, lw=0.8, ls="-." if k_ok else ":")
                ax.plot([3.0], [k], marker="^", color=col, mfc="white" if not k_ok else col, ms=7)
            if b > 0:
                ax.plot([float(p["tau_min_s"])], [float(p["adev_min"])], marker="*", color=col,
                        mfc="white" if not b_ok else col, ms=11)
        lo = min(tau) / 2
        hi = max(tau) * 2
        ax.set_xlim(lo, max(hi, 6.0))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("tau (s)")
        ax.set_ylabel(f"Allan deviation ({unit})")
        ax.set_title(f"{sensor}: -1/2 line = N at 1 s (square), +1/2 line = K at 3 s (triangle),\n"
                     f"minimum = 0.664 B (star); open marker or dotted line = upper bound", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        sec = ax.secondary_yaxis("right", functions=(lambda v, c=conv: v * c, lambda v, c=conv: v / c))
        sec.set_ylabel(f"({conv_unit})")
    fig.tight_layout()
    out = os.path.join(top, "allan.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
