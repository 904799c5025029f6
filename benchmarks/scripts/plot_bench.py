#!/usr/bin/env python3
"""The figures of a seanav-bench output folder (docs/benchmarks.md).

Usage: plot_bench.py OUT   (OUT holds results.json and runs/, as seanav-bench writes them)
Writes OUT/figures/:
  track_<group>.png      the paper's figure: true track, GPS fixes, INS alone, INS+GPS (first seed)
  errors_<group>.png     north position error over time per estimator with its +-3 sigma
                         envelope, the Cramer-Rao bound's +-3 sigma dashed (first seed)
  nees_<group>.png       position NEES averaged over the seeds, epoch by epoch, with the 95%
                         interval of an N-run average of chi-square(3)
  outages.png            largest horizontal error inside each GNSS outage against its length
                         (INS alone left out: it has drifted since the start)
  bound_ratio.png        3D position RMS over the Cramer-Rao bound per estimator (95% intervals)
  log_<name>.png         a real log: the largest horizontal error in each outage of its schedule
                         per estimator (against the withheld fixes; INS alone left out), and
                         each estimator's yaw minus the reference's with every fix
Needs Debian's python3-matplotlib and python3-numpy (scripts/setup.sh installs them).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]


def color(labels, label):
    return COLORS[labels.index(label) % len(COLORS)]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def column(rows, key):
    out = []
    for r in rows:
        v = r.get(key, "nan")
        try:
            out.append(float(v))
        except ValueError:
            out.append(math.nan)
    return np.array(out)


def break_gaps(t, *ys):
    """NaN-separated copies, so lines do not bridge gaps in time (a filter has no epochs in a
    GNSS outage): a gap is a step over 1.5 times the median step."""
    if len(t) < 3:
        return (t,) + ys
    dt = np.diff(t)
    cut = np.where(dt > 1.5 * np.median(dt))[0]
    if len(cut) == 0:
        return (t,) + ys
    out = [np.insert(t.astype(float), cut + 1, np.nan)]
    for y in ys:
        out.append(np.insert(y.astype(float), cut + 1, np.nan))
    return tuple(out)


def slug(group):
    return group.replace("/", "_")


def labels_of(group):
    return [e["label"] for e in group["estimators"]]


def track_figure(out, group, run_dir, figs):
    path = os.path.join(run_dir, "track.csv")
    if not os.path.exists(path):
        return
    rows = read_csv(path)
    by = {}
    for r in rows:
        by.setdefault(r["source"], []).append(r)
    labels = labels_of(group)
    fused = "paper_ekf" if "paper_ekf" in by else ("eskf" if "eskf" in by else None)
    if "ins" not in by or fused is None:
        return
    fig, ax = plt.subplots(figsize=(7.5, 6))
    t = by["truth"]
    ax.plot(column(t, "east_m"), column(t, "north_m"), "k-", lw=2.0, label="true track")
    g = by.get("gnss_fix", [])
    ax.plot(column(g, "east_m"), column(g, "north_m"), ".", ms=3, color="0.55", label="GPS fixes")
    ins = by["ins"]
    ax.plot(column(ins, "east_m"), column(ins, "north_m"), "-", lw=1.2, color=color(labels, "ins"),
            label="INS alone")
    f = by[fused]
    ax.plot(column(f, "east_m"), column(f, "north_m"), "-", lw=1.2, color=color(labels, fused),
            label=f"INS+GPS ({fused})")
    if fused != "eskf" and "eskf" in by:
        e = by["eskf"]
        ax.plot(column(e, "east_m"), column(e, "north_m"), "--", lw=1.0,
                color=color(labels, "eskf"), label="INS+GPS (eskf)")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    # The frame is the true track's with a margin: INS alone may drift kilometres away.
    # INS alone stays in it if it keeps within twice the track's size (the paper's manoeuvres).
    tn, te = column(t, "north_m"), column(t, "east_m")
    ins_n, ins_e = column(ins, "north_m"), column(ins, "east_m")
    size = max(np.ptp(tn), np.ptp(te), 1.0)
    pad = max(50.0, 0.15 * size)
    if (ins_n.min() > tn.min() - 2 * size and ins_n.max() < tn.max() + 2 * size and
            ins_e.min() > te.min() - 2 * size and ins_e.max() < te.max() + 2 * size):
        tn, te = np.concatenate([tn, ins_n]), np.concatenate([te, ins_e])
    ax.set_xlim(te.min() - pad, te.max() + pad)
    ax.set_ylim(tn.min() - pad, tn.max() + pad)
    ax.set_aspect("equal", adjustable="datalim")
    if (ins_n.min() < tn.min() - pad or ins_n.max() > tn.max() + pad or
            ins_e.min() < te.min() - pad or ins_e.max() > te.max() + pad):
        end = math.hypot(ins_n[-1] - tn[-1], ins_e[-1] - te[-1])
        ax.text(0.02, 0.02, f"INS alone leaves the frame: {end / 1000:.1f} km off at the end",
                transform=ax.transAxes, fontsize=8, color=color(labels, "ins"))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=9, framealpha=0.8)
    ax.set_title(f"{group['group']}: tracks, seed {group['seeds'][0]} (local level at the start)")
    name = f"track_{slug(group['group'])}.png"
    fig.tight_layout()
    fig.savefig(os.path.join(out, "figures", name), dpi=110)
    plt.close(fig)
    figs.append(name)


def errors_figure(out, group, run_dir, figs):
    labels = [l for l in labels_of(group) if "/online" not in l and l != "ins"]
    labels = [l for l in labels if os.path.exists(os.path.join(run_dir, f"{l}.csv"))]
    if not labels:
        return
    bound = None
    if os.path.exists(os.path.join(run_dir, "bound.csv")):
        b = read_csv(os.path.join(run_dir, "bound.csv"))
        bound = {"t": column(b, "t_s")}
        for k in "SFL":
            bound[k] = column(b, f"{k}_n_m")
    kinds = {e["label"]: e.get("bound", "") for e in group["estimators"]}
    fig, axes = plt.subplots(len(labels), 1, figsize=(10, 1.9 * len(labels) + 0.8), sharex=True,
                             squeeze=False)
    for ax, label in zip(axes[:, 0], labels):
        rows = read_csv(os.path.join(run_dir, f"{label}.csv"))
        t, e, s = break_gaps(column(rows, "t_s"), column(rows, "dn_m"), column(rows, "sn_m"))
        c = color(labels_of(group), label)
        ax.plot(t, e, "-", lw=0.8, color=c, label=f"{label}:\nnorth error")
        if np.isfinite(s).any():
            ax.fill_between(t, -3 * s, 3 * s, color=c, alpha=0.18, lw=0, label="+-3 sigma (own)")
        k = kinds.get(label, "")
        if bound is not None and k:
            ax.plot(bound["t"], 3 * bound[k], "k--", lw=0.8, label=f"+-3 sigma bound {k}")
            ax.plot(bound["t"], -3 * bound[k], "k--", lw=0.8)
        lim = np.nanpercentile(np.abs(np.concatenate([e, 3 * s[np.isfinite(s)]])), 99.5)
        if np.isfinite(lim) and lim > 0:
            ax.set_ylim(-1.3 * lim, 1.3 * lim)
        ax.set_ylabel("m")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, framealpha=0.8)
    axes[-1, 0].set_xlabel("time (s)")
    axes[0, 0].set_title(f"{group['group']}: north position error (true - estimate), seed "
                         f"{group['seeds'][0]}")
    fig.tight_layout()
    name = f"errors_{slug(group['group'])}.png"
    fig.savefig(os.path.join(out, "figures", name), dpi=100)
    plt.close(fig)
    figs.append(name)


def nees_figure(out, group, runs_root, figs):
    lo, hi = group["nees_interval_3dof"]
    labels = [l for l in labels_of(group) if l not in ("ins", "gnss")]
    fig, ax = plt.subplots(figsize=(9.5, 4))
    drawn = False
    for label in labels:
        series = {}
        n = 0
        for seed in group["seeds"]:
            p = os.path.join(runs_root, group["group"], f"seed{seed}",
                             label.replace("/online", ".online") + ".csv")
            if not os.path.exists(p):
                continue
            n += 1
            for r in read_csv(p):
                try:
                    v = float(r["nees_pos"])
                except ValueError:
                    continue
                series.setdefault(r["t_s"], []).append(v)
        if n == 0:
            continue
        ts = sorted((float(k), np.mean(v)) for k, v in series.items() if len(v) == n)
        if not ts:
            continue
        t, m = break_gaps(np.array([x[0] for x in ts]), np.array([x[1] for x in ts]))
        ax.plot(t, m, "-", lw=0.7, color=color(labels_of(group), label), label=label)
        drawn = True
    if not drawn:
        plt.close(fig)
        return
    ax.axhspan(lo, hi, color="0.5", alpha=0.18, label=f"95% interval, {len(group['seeds'])} runs")
    ax.axhline(3.0, color="k", lw=0.8, ls=":")
    ax.set_yscale("log")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("position NEES (3 dof), mean over seeds")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, framealpha=0.8)
    ax.set_title(f"{group['group']}: NEES over time, {len(group['seeds'])} seeds")
    fig.tight_layout()
    name = f"nees_{slug(group['group'])}.png"
    fig.savefig(os.path.join(out, "figures", name), dpi=100)
    plt.close(fig)
    figs.append(name)


def outage_figure(out, aggregate, figs):
    pts = {}
    for g in aggregate:
        for e in g["estimators"]:
            # INS alone has drifted since the start: its errors say nothing about outages.
            if "/online" in e["label"] or e["estimator"] == "ins":
                continue
            for o in e["outages"]:
                m = o["max_h_m"]
                if m["mean"] is None:
                    continue
                pts.setdefault(e["label"], []).append(
                    (o["duration_s"], m["mean"], m["se"] or 0.0, g["group"]))
    if not pts:
        return
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    labels = list(pts)
    for i, label in enumerate(labels):
        p = sorted(pts[label])
        # A small horizontal offset per estimator keeps the error bars apart.
        x = np.array([q[0] for q in p]) * (1.0 + 0.025 * (i - len(labels) / 2))
        ax.errorbar(x, [q[1] for q in p], yerr=[q[2] for q in p], fmt="o-", ms=4, lw=1, capsize=2,
                    color=COLORS[i % len(COLORS)], label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("outage length (s)")
    ax.set_ylabel("largest horizontal error in the outage (m)")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(loc="upper left", fontsize=8, framealpha=0.8)
    ax.set_title("GNSS outages: mean over seeds +- standard error (INS alone left out)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "figures", "outages.png"), dpi=110)
    plt.close(fig)
    figs.append("outages.png")


def bound_figure(out, aggregate, figs):
    groups = [g for g in aggregate if g.get("bound")]
    if not groups:
        return
    labels = []
    for g in groups:
        for e in g["estimators"]:
            if "rms_over_bound_pos" in e["metrics"] and e["label"] not in labels:
                labels.append(e["label"])
    if not labels:
        return
    fig, ax = plt.subplots(figsize=(max(7.5, 0.32 * len(groups) * len(labels) + 4), 4.5))
    width = 0.8 / len(labels)
    for i, label in enumerate(labels):
        xs, ys, lo, hi = [], [], [], []
        for j, g in enumerate(groups):
            e = next((e for e in g["estimators"] if e["label"] == label), None)
            if e is None or "rms_over_bound_pos" not in e["metrics"]:
                continue
            s = e["metrics"]["rms_over_bound_pos"]
            xs.append(j + (i - (len(labels) - 1) / 2) * width)
            ys.append(s["mean"])
            lo.append(s["mean"] - (s["lo"] if s["lo"] is not None else s["mean"]))
            hi.append((s["hi"] if s["hi"] is not None else s["mean"]) - s["mean"])
        ax.bar(xs, ys, width * 0.95, yerr=[lo, hi], capsize=2, color=COLORS[i % len(COLORS)],
               label=f"{label} ({next(e['bound'] for g in groups for e in g['estimators'] if e['label'] == label)})")
    ax.axhline(1.0, color="k", lw=0.9, ls="--")
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([g["group"].replace("/", "\n") for g in groups], fontsize=8)
    ax.set_ylabel("3D position RMS / Cramer-Rao bound")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, framealpha=0.8,
              title="estimator (bound)\nS smoothing, F filtering,\nL lag", title_fontsize=7)
    ax.set_title("RMS over the bound: mean over seeds with 95% intervals (1 = efficient)",
                 fontsize=10)
    # Bars far above the bound (e.g. the paper's EKF far from its model) are cut at 3 and
    # labelled with their value, so the ones near 1 stay readable.
    top = min(3.0, max(1.3, max((b.get_height() for b in ax.patches), default=1.0) * 1.25))
    ax.set_ylim(0, top)
    for b in ax.patches:
        if b.get_height() > top:
            ax.text(b.get_x() + b.get_width() / 2, top * 0.97, f"{b.get_height():.3g}",
                    ha="center", va="top", fontsize=7, rotation=90, color="white")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "figures", "bound_ratio.png"), dpi=110)
    plt.close(fig)
    figs.append("bound_ratio.png")


def log_figure(out, log, figs):
    """A real log of the suite: per-outage maxima (log scale) and the yaw against the
    reference estimator."""
    if log.get("skipped") or not log.get("estimators"):
        return
    name = log["name"]
    run_dir = os.path.join(out, "runs", "log", name)
    ests = [e for e in log["estimators"]
            if e["estimator"] != "ins" and any(o["max_h_m"] is not None for o in e["outages"])]
    if not ests:
        return
    labels = [e["label"] for e in log["estimators"]]
    fig, (ax, ay) = plt.subplots(2, 1, figsize=(10, 7.5))
    n_out = len(ests[0]["outages"])
    width = 0.8 / len(ests)
    for i, e in enumerate(ests):
        x = np.arange(n_out) + (i - (len(ests) - 1) / 2) * width
        y = [o["max_h_m"] if o["max_h_m"] is not None else math.nan for o in e["outages"]]
        med = e.get("median_max_h_m")
        ax.bar(x, y, width, color=color(labels, e["label"]),
               label=f"{e['label']} (median {med:.2f} m)" if med is not None else e["label"])
    ax.set_yscale("log")
    ax.set_xticks(range(n_out))
    ax.set_xticklabels([f"{o['start_s']:.0f}" for o in ests[0]["outages"]], fontsize=8)
    ax.set_xlabel("outage start (s); each %.0f s long" % ests[0]["outages"][0]["length_s"])
    ax.set_ylabel("largest horizontal error (m)")
    ax.grid(True, axis="y", which="both", alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, framealpha=0.8)
    q = log["schedule"]["score_quality"]
    ax.set_title(f"{name}: GNSS withheld on the schedule, scored on the withheld fixes"
                 + (" of quality " + ",".join(str(v) for v in q) if q else ""), fontsize=10)
    ref = log.get("yaw_reference")
    path = os.path.join(run_dir, "yaw.csv")
    if ref and os.path.exists(path):
        rows = read_csv(path)
        within = ref["within_deg"]
        for e in log["estimators"]:
            if e["estimator"] in ("ins", "paper_ekf"):
                continue
            r = [x for x in rows if x["label"] == e["label"]]
            if not r:
                continue
            t, dy = break_gaps(column(r, "t_s"), column(r, "dyaw_deg"))
            ay.plot(t, dy, lw=0.8, color=color(labels, e["label"]), label=e["label"])
        ay.axhspan(-within, within, color="0.85", zorder=0)
        ay.set_ylim(-5 * within, 5 * within)
        ay.set_xlabel("t (s)")
        ay.set_ylabel(f"yaw - {ref['label']}'s (deg)")
        ay.grid(True, alpha=0.3)
        ay.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, framealpha=0.8)
        ay.set_title(f"with every fix: yaw against {ref['label']}'s (shaded: within {within:g} "
                     "deg; INS alone and the paper's EKF left out)", fontsize=10)
    else:
        ay.axis("off")
    fig.tight_layout()
    fname = f"log_{slug(name)}.png"
    fig.savefig(os.path.join(out, "figures", fname), dpi=100)
    plt.close(fig)
    figs.append(fname)


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) == 2 else 2)
    out = sys.argv[1]
    with open(os.path.join(out, "results.json")) as f:
        results = json.load(f)
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    runs_root = os.path.join(out, "runs")
    figs = []
    for g in results["aggregate"]:
        run_dir = os.path.join(runs_root, g["group"], f"seed{g['seeds'][0]}")
        track_figure(out, g, run_dir, figs)
        errors_figure(out, g, run_dir, figs)
        nees_figure(out, g, runs_root, figs)
    outage_figure(out, results["aggregate"], figs)
    bound_figure(out, results["aggregate"], figs)
    for log in results.get("logs", []):
        log_figure(out, log, figs)
    print(f"plot_bench.py: wrote {len(figs)} figures to {os.path.join(out, 'figures')}/")


if __name__ == "__main__":
    main()
