#!/usr/bin/env python3
"""The shared drive log's table: every estimator with GNSS withheld in 15 s and 30 s windows.

Usage: drive_log.py [--bin DIR] [--out DIR] [--log-dir DIR] [--estimators a,b,...]
                    [--align given|wahba|level_cog]

Imports ../shared/data/rtklibexplorer_drive/ (not part of seanav; skipped, saying so, when it is
absent) with data/logs/rtklibexplorer_drive/import.yaml, runs each estimator with seanav-run
--drop-gnss over the windows below, and prints the maximum horizontal error in each window
against the withheld RTK fixes (their own error, about 1 cm, is included), with the RMS over the
window. Writes OUT/table.md and OUT/<estimator>/ (seanav-run's output, dropped.csv among it).
Plain Python 3 (no packages needed).
"""
import argparse
import csv
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))

# Windows (s after the data set's t = 0, length s), spread over the drive: the car is at rest
# for the first ~37 s; 15 s and 30 s windows alternate with at least 45 s of GNSS between them
# for the filters to re-converge. The drive ends at about 548 s.
WINDOWS = [(60, 15), (120, 30), (195, 15), (255, 30), (330, 15), (390, 30), (465, 15),
           (500, 30)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(SOURCE, "build", "release", "bin"),
                    help="folder of the seanav programs (default: build/release/bin)")
    ap.add_argument("--out", default="drive_log", help="output folder (default: ./drive_log)")
    ap.add_argument("--log-dir", default=os.path.join(SOURCE, "..", "shared", "data",
                                                      "rtklibexplorer_drive"),
                    help="the log's folder (default: ../shared/data/rtklibexplorer_drive)")
    ap.add_argument("--estimators", default="ins,gnss,paper_ekf,eskf,rts,window,batch",
                    help="comma-separated estimators (default: all)")
    ap.add_argument("--set", action="append", default=[],
                    help="ESTIMATOR:KEY=VALUE passed to that estimator (repeatable)")
    ap.add_argument("--align", default="given", choices=["given", "wahba", "level_cog"],
                    help="seanav-run --align: given (the config's levelled attitude and yaw, the "
                    "default) or an alignment over the first 60 s, the estimators starting there")
    a = ap.parse_args()
    if not os.path.exists(os.path.join(a.log_dir, "imu_1934.csv")):
        print(f"drive_log.py: the shared drive log is not at {a.log_dir} (it is not part of "
              "seanav); skipped")
        return 0
    os.makedirs(a.out, exist_ok=True)
    data = os.path.join(a.out, "dataset")
    subprocess.run([os.path.join(a.bin, "seanav-import"), "rtklibexplorer_drive", "--out", data,
                    "--log-dir", a.log_dir], check=True, stdout=subprocess.DEVNULL)
    drop = ",".join(f"{s}:{n}" for s, n in WINDOWS)
    rows = {}
    for est in a.estimators.split(","):
        out = os.path.join(a.out, est)
        cmd = [os.path.join(a.bin, "seanav-run"), "-e", est, "-d", data, "-o", out,
               "--drop-gnss", drop, "--align", a.align]
        for s in a.set:
            e, kv = s.split(":", 1)
            if e == est:
                cmd += ["--set", kv]
        print("drive_log.py: " + " ".join(cmd), file=sys.stderr)
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            print(r.stderr, file=sys.stderr)
            rows[est] = None
            continue
        with open(os.path.join(out, "dropped.csv")) as f:
            rows[est] = list(csv.DictReader(f))
    head = "| estimator | " + " | ".join(f"{s} s +{n} s" for s, n in WINDOWS) + " |"
    lines = ["max horizontal error in each window (m), against the withheld RTK fixes", "",
             head, "|" + "---|" * (len(WINDOWS) + 1)]
    for est, sc in rows.items():
        if sc is None:
            cells = ["failed"] * len(WINDOWS)
        else:
            cells = []
            for x in sc:
                n, miss = int(x["fixes"]), int(x["missing"])
                v = float(x["max_h_m"])
                # No estimate inside the window (gnss alone has none while GNSS is withheld).
                cells.append("-" if miss == n or v != v else f"{v:.2f}")
        lines.append(f"| {est} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
