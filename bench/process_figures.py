#!/usr/bin/env python3
"""Whole-process figures of a command: wall time and peak RSS, median of N runs.

Usage: bench/process_figures.py [--runs 5] [--warm 1] -- COMMAND [ARG...]

Figures are the whole process's: loading the program and its shared libraries, static
initialisation, the work, and exit. Two ways, each N runs, output discarded:
  - `/usr/bin/time -v` (GNU time): its wall clock has a resolution of 10 ms;
  - the process started directly and reaped with wait4(2), timed with a monotonic clock
    around spawn and wait (what GNU time does, read to the microsecond), with its CPU time
    (user + system), which a busy machine disturbs less than wall time. Its peak RSS is not
    shown: posix_spawn's child starts in this Python process's memory, and the kernel keeps
    that high-water mark across exec, so it would read as Python's ~15 MB.
Prints the median wall time and median peak RSS of each, and every run's figures. `--warm`
runs are made first and not counted (the page cache). Figures go to docs/benchmarks.md with
the machine, date and command.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time


def one_run(command):
    result = subprocess.run(["/usr/bin/time", "-v", *command], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    text = result.stderr
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)", text)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
    status = re.search(r"Exit status: (\d+)", text)
    if not wall or not rss:
        sys.exit("cannot read /usr/bin/time -v output:\n" + text)
    hours, minutes, seconds = int(wall.group(1) or 0), int(wall.group(2)), float(wall.group(3))
    return (hours * 3600 + minutes * 60 + seconds) * 1000.0, int(rss.group(1)) / 1024.0, int(status.group(1))


def direct_run(command):
    devnull = os.open(os.devnull, os.O_WRONLY)
    start = time.perf_counter()
    pid = os.posix_spawnp(command[0], command, os.environ, file_actions=[
        (os.POSIX_SPAWN_DUP2, devnull, 1), (os.POSIX_SPAWN_DUP2, devnull, 2)])
    _, status, usage = os.wait4(pid, 0)
    wall = (time.perf_counter() - start) * 1000.0
    os.close(devnull)
    return wall, usage.ru_maxrss / 1024.0, os.waitstatus_to_exitcode(status), (usage.ru_utime + usage.ru_stime) * 1000.0


def summary(name, runs):
    if any(run[2] != 0 for run in runs):
        sys.exit(f"the command failed (exit status {[run[2] for run in runs]})")
    walls, rsss = [run[0] for run in runs], [run[1] for run in runs]
    if len(runs[0]) > 3:  # wait4: wall and CPU time
        return (f"{name}: median wall {statistics.median(walls):.1f} ms, median CPU (user+sys) "
                f"{statistics.median(run[3] for run in runs):.1f} ms (runs: {', '.join(f'{r[0]:.1f}' for r in runs)} ms)")
    return (f"{name}: median wall {statistics.median(walls):.0f} ms, median peak RSS "
            f"{statistics.median(rsss):.1f} MB (runs: {', '.join(f'{r[0]:.0f} ms/{r[1]:.1f} MB' for r in runs)})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--warm", type=int, default=1)
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command or args.runs < 1:
        parser.error("give --runs >= 1 and a command after --")
    for _ in range(args.warm):
        one_run(command)
    print(summary("/usr/bin/time -v", [one_run(command) for _ in range(args.runs)]))
    for _ in range(args.warm):
        direct_run(command)
    print(summary("wait4", [direct_run(command) for _ in range(args.runs)]))


if __name__ == "__main__":
    main()
