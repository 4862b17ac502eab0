#!/usr/bin/env python3
"""Runs the scaling study (bench/learn_scaling.cpp) over its grid, one process per point, and
writes docs/scaling_study.csv and three charts (gnuplot, PNG) in docs/:
  scaling_objects.png      objects 5 -> 200 at 1,000 experiences
  scaling_experiences.png  experiences 100 -> 100,000 at 10 objects
  scaling_symbols.png      extra symbols 0 -> 32 at 10 objects, 1,000 experiences
each for batch and incremental+exact: learning CPU time (batch: one Fit on all experiences;
incremental+exact: the sum of all updates) and peak resident memory.
  python3 bench/scaling_study.py [--build build] [--quick] [--timeout 600]
  python3 bench/scaling_study.py --from-csv docs/scaling_study.csv   (the charts again, from the data)
A point that takes longer than --timeout seconds is left out (listed on stderr and in the CSV
with empty figures).
gnuplot (Debian's gnuplot-nox) draws the charts; without it only the CSV is written.
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys

FIELDS = ["setting", "objects", "experiences", "symbols", "stored", "rules", "score", "seconds",
          "median_update_ms", "p90_update_ms", "last_tenth_update_ms", "peak_rss_mb", "cpu_seconds"]


def grid(quick):
    objects = [5, 10, 20, 50, 100, 200]
    experiences = [100, 1000, 10000, 100000]
    symbols = [0, 4, 8, 16, 32]
    if quick:
        objects, experiences, symbols = [5, 20], [100, 1000], [0, 8]
    points = []
    for setting in ("batch", "incremental+exact"):
        points += [("objects", setting, o, 1000, 0) for o in objects]
        points += [("experiences", setting, 10, e, 0) for e in experiences]
        points += [("symbols", setting, 10, 1000, k) for k in symbols]
    return points


def plot(rows, study, x, xlabel, out, logx=True):
    gnuplot = shutil.which("gnuplot")
    if not gnuplot:
        print("gnuplot not found: no chart", file=sys.stderr)
        return
    data = {}
    for r in rows:
        if r["study"] == study and r["seconds"]:
            data.setdefault(r["setting"], []).append((float(r[x]), float(r["cpu_seconds"]), float(r["peak_rss_mb"])))
    files = []
    for setting, values in data.items():
        path = out + "." + setting.replace("+", "_") + ".dat"
        with open(path, "w") as f:
            for v in sorted(values):
                f.write("%g %g %g\n" % v)
        files.append((setting, path))
    plots_time = ", ".join(f"'{p}' using 1:2 with linespoints title '{s}'" for s, p in files)
    plots_rss = ", ".join(f"'{p}' using 1:3 with linespoints title '{s}'" for s, p in files)
    script = f"""
set terminal pngcairo size 1000,420 font 'sans,10'
set output '{out}'
set multiplot layout 1,2 title 'rulelab learning against {xlabel} (slippery gripper world, declared noise)'
{'set logscale x' if logx else 'unset logscale x'}
set logscale y
set grid
set key top left
set xlabel '{xlabel}'
set ylabel 'learning CPU time (s)'
plot {plots_time}
unset logscale y
set logscale y
set ylabel 'peak resident memory (MB)'
plot {plots_rss}
unset multiplot
"""
    subprocess.run([gnuplot], input=script, text=True, check=True)
    for _, p in files:
        os.remove(p)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="docs")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--from-csv", help="draw the charts from this CSV instead of running the grid")
    args = ap.parse_args()
    if args.from_csv:
        with open(args.from_csv, newline="") as f:
            draw(list(csv.DictReader(f)), args.out)
        return
    exe = os.path.join(args.build, "bench", "learn_scaling")
    rows = []
    for study, setting, o, e, k in grid(args.quick):
        try:
            line = subprocess.run([exe, "--objects", str(o), "--experiences", str(e), "--symbols", str(k), "--setting",
                                   setting], capture_output=True, text=True, check=True,
                                  timeout=args.timeout).stdout.strip().splitlines()[0]
        except subprocess.TimeoutExpired:
            print(f"{study} {setting} objects {o} experiences {e} symbols {k}: over {args.timeout:g} s, left out",
                  file=sys.stderr, flush=True)
            line = f"{setting},{o},{e},{k}" + "," * (len(FIELDS) - 4)
        row = dict(zip(FIELDS, line.split(",")))
        row["study"] = study
        rows.append(row)
        print(study, line, flush=True)
    with open(os.path.join(args.out, "scaling_study.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["study"] + FIELDS)
        w.writeheader()
        w.writerows(rows)
    draw(rows, args.out)


def draw(rows, out):
    plot(rows, "objects", "objects", "objects", os.path.join(out, "scaling_objects.png"))
    plot(rows, "experiences", "experiences", "experiences", os.path.join(out, "scaling_experiences.png"))
    plot(rows, "symbols", "symbols", "extra symbols", os.path.join(out, "scaling_symbols.png"), logx=False)


if __name__ == "__main__":
    main()
