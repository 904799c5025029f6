#!/usr/bin/env python3
"""The paper's figure for one scenario run by seanav-paper.

Usage: plot_paper.py DIR   (DIR holds dataset/ and one folder per estimator)
Writes DIR/<scenario>.png: (a) the horizontal track: truth, GPS, INS and INS+GPS; (b) the
horizontal position error over time of every estimator. Needs Debian's python3-matplotlib.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

A, E2 = 6378137.0, 6.69437999014e-3  # WGS-84 (plotting only: local metres from the start)


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_paper.py: {path}: no rows")
    return rows


def local_ne(rows, lat0, lon0, lat_key="lat_deg", lon_key="lon_deg"):
    s = math.sin(math.radians(lat0))
    d = 1.0 - E2 * s * s
    rm, rn = A * (1 - E2) / d ** 1.5, A / math.sqrt(d)
    n = [(float(r[lat_key]) - lat0) * math.radians(1) * rm for r in rows]
    e = [(float(r[lon_key]) - lon0) * math.radians(1) * rn * math.cos(math.radians(lat0)) for r in rows]
    return n, e


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) == 2 else 2)
    top = sys.argv[1]
    name = os.path.basename(os.path.normpath(top))
    truth = read(os.path.join(top, "dataset", "truth.csv"))
    gnss = read(os.path.join(top, "dataset", "gnss.csv"))
    lat0, lon0 = float(truth[0]["lat_deg"]), float(truth[0]["lon_deg"])
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5.5))
    tn, te = local_ne(truth, lat0, lon0)
    gn, ge = local_ne(gnss, lat0, lon0)
    ax.plot(te, tn, "k-", lw=2.0, label="true track")
    ax.plot(ge, gn, ".", color="0.55", ms=3, label="GPS")
    styles = {"ins": ("tab:red", "-", "INS"), "paper_ekf": ("tab:blue", "-", "INS+GPS (paper EKF)"),
              "eskf": ("tab:green", "--", "INS+GPS (ESKF)"), "rts": ("tab:purple", ":", "RTS smoother")}
    for est, (col, ls, label) in styles.items():
        p = os.path.join(top, est, "estimate.csv")
        if os.path.exists(p):
            n, e = local_ne(read(p), lat0, lon0)
            ax.plot(e, n, color=col, ls=ls, lw=1.4, label=label)
    # Frame the truth and the GPS; the INS drifts out of it, which is the point.
    xs, ys = te + ge, tn + gn
    pad = 0.15 * max(max(xs) - min(xs), max(ys) - min(ys), 20.0)
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title(f"{name}: horizontal track")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    for est, col in (("ins", "tab:red"), ("gnss", "0.45"), ("paper_ekf", "tab:blue"), ("eskf", "tab:green"),
                     ("rts", "tab:purple")):
        p = os.path.join(top, est, "errors.csv")
        if os.path.exists(p):
            rows = read(p)
            t = [float(r["t_s"]) for r in rows]
            h = [max(float(r["dp_h_m"]), 1e-3) for r in rows]
            bx.semilogy(t, h, color=col, lw=1.2, label={"gnss": "GPS"}.get(est, est))
    bx.set_xlabel("time (s)")
    bx.set_ylabel("horizontal position error (m)")
    bx.set_title(f"{name}: position error")
    bx.grid(True, which="both", alpha=0.3)
    bx.legend(loc="best", fontsize=8)
    fig.tight_layout()
    out = os.path.join(top, f"{name}.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
