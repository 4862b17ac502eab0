#!/usr/bin/env python3
"""Wall time of `rulelab sweep` on 1, 2 and 4 MPI ranks, and what distributing a pair costs
(docs/benchmarks.md, "Sweeps over MPI").

Usage: bench/sweep_scaling.py [--rulelab build/cli/rulelab] [--mpirun mpirun] [--repeat 3]

1. A fixed sweep (2 cells × 16 runs of 60 steps, two settings: 32 pairs) on one
   process (--no-mpi, --jobs 1 and 2) and under `mpirun -np 1, 2, 4` (rank 0 computes one pair
   at a time besides gathering; 4 ranks oversubscribe the 2 cores).
2. The overhead per pair: a sweep of 2000 pairs that do almost nothing (1 step of one setting),
   in one process (--jobs 1: running and storing a pair) and under `mpirun -np 2 --jobs 0`
   (rank 0 only gathers, rank 1 runs every pair: the same plus a request, an assignment and a
   result message). The difference per pair is the distribution's cost.
Each figure is the median of --repeat runs; every run writes a fresh directory.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def spec(tmp, name, base, grid=None):
    s = {"name": name, "base": base}
    if grid:
        s["grid"] = grid
    path = os.path.join(tmp, name + ".json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump(s, f)
    return path


def timed(args, counter):
    counter[0] += 1
    start = time.monotonic()
    subprocess.run(args, cwd=ROOT, env=MPI_ENV, check=True, stdout=subprocess.DEVNULL)
    return time.monotonic() - start


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--rulelab", default=os.path.join(ROOT, "build", "cli", "rulelab"))
    p.add_argument("--mpirun", default="mpirun")
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        counter = [0]

        def median(make_args):
            return statistics.median(timed(make_args(os.path.join(tmp, f"out{counter[0]}")), counter)
                                     for _ in range(a.repeat))

        fixed = spec(tmp, "fixed", {"world": "rules:data/worlds/slippery", "settings": ["batch", "incremental"],
                                    "runs": 16, "steps": 60, "seed": 1}, {"learner.alpha": [0.5, 1.0]})
        tiny = spec(tmp, "tiny", {"world": "rules:data/worlds/slippery", "settings": ["batch"], "runs": 2000,
                                  "steps": 1, "seed": 1})
        sweep = [a.rulelab, "sweep", "--spec"]
        print(f"fixed sweep: 32 pairs; median of {a.repeat}; load average before: {os.getloadavg()}")
        rows = [("one process, --jobs 1", lambda out: sweep + [fixed, "--out", out, "--no-mpi", "--jobs", "1"]),
                ("one process, --jobs 2", lambda out: sweep + [fixed, "--out", out, "--no-mpi", "--jobs", "2"])]
        for n in (1, 2, 4):
            rows.append((f"mpirun -np {n}", lambda out, n=n: [a.mpirun, "--oversubscribe", "-np", str(n)] + sweep +
                         [fixed, "--out", out]))
        base = None
        for name, make in rows:
            t = median(make)
            base = base or t
            print(f"  {name:24s} {t:7.2f} s   speed-up {base / t:4.2f}")
        print(f"tiny pairs: 2000 pairs of 1 step; median of {a.repeat}")
        alone = median(lambda out: sweep + [tiny, "--out", out, "--no-mpi", "--jobs", "1"])
        remote = median(lambda out: [a.mpirun, "--oversubscribe", "-np", "2"] + sweep +
                        [tiny, "--out", out, "--jobs", "0"])
        start = median(lambda out: [a.mpirun, "--oversubscribe", "-np", "2", "/bin/true"])
        print(f"  one process, --jobs 1     {alone:7.2f} s   {1e3 * alone / 2000:6.3f} ms per pair")
        print(f"  mpirun -np 2 --jobs 0     {remote:7.2f} s   {1e3 * remote / 2000:6.3f} ms per pair")
        print(f"  mpirun -np 2 /bin/true    {start:7.2f} s   (the launch, once per job)")
        print(f"  distribution: {1e3 * (remote - start - alone) / 2000:6.3f} ms per pair "
              f"(MPI wall - launch - one process's wall) / pairs")
        print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
