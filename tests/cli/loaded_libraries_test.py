#!/usr/bin/env python3
"""Which shared libraries each `rulelab` command loads (docs/architecture.md, "Modules").

Runs the built program with LD_DEBUG=files, which makes the dynamic loader name every library it
maps, at start and by dlopen, and checks that the commands that never draw, serve or simulate
physics load neither OSMesa (with LLVM), cpp-httplib (with OpenSSL), SQLite nor Bullet, while the
commands that use them do load them (so the check is seen to work).

Usage: RULELAB=build/cli/rulelab RULELAB_SOURCE_DIR=. tests/cli/loaded_libraries_test.py
"""
import os
import re
import subprocess
import sys
import tempfile

HEAVY = {
    "renderer": ["libOSMesa.so", "libLLVM-"],
    "server": ["libcpp-httplib.so", "libssl.so", "libsqlite3.so"],
    "desk physics": ["libBulletDynamics.so", "libBulletCollision.so"],
    "MPI": ["libmpi.so", "libopen-pal.so", "libpmix.so"],
}


def loaded(rulelab, args, cwd):
    """The file names the dynamic loader mapped while `rulelab args` ran, and its exit code."""
    # Open MPI runs as root (CI) only when told; harmless otherwise.
    env = dict(os.environ, LD_DEBUG="files", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    if "--mpi" in args:
        # Open MPI's own leaks would fail the Sanitize build's run at exit (tests/cli/CMakeLists.txt,
        # the sweep cases); what is checked here is which libraries are loaded.
        env["ASAN_OPTIONS"] = (env.get("ASAN_OPTIONS", "") + ":detect_leaks=0").lstrip(":")
    result = subprocess.run([rulelab, *args], env=env, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)
    names = set(re.findall(r"file=(\S+)\s+\[", result.stderr))
    return {os.path.basename(n) for n in names}, result.returncode


def main():
    rulelab = os.environ["RULELAB"]
    source = os.environ["RULELAB_SOURCE_DIR"]
    desktop = os.path.join(source, "data", "libprada", "desktop")
    world = os.path.join(source, "data", "worlds", "slippery")
    symbols, data = os.path.join(desktop, "symbols.dat"), os.path.join(desktop, "data.dat")
    rules = os.path.join(desktop, "libprada_learned_rules.dat")
    failures = []
    with tempfile.TemporaryDirectory() as out:
        light = {
            "--help": ["--help"],
            "learn": ["learn", "--symbols", symbols, "--data", data],
            "score": ["score", "--symbols", symbols, "--data", data, "--rules", rules],
            "check": ["check", "--symbols", symbols, "--data", data],
            "evaluate": ["evaluate", "--symbols", symbols, "--rules", rules, "--data", data],
            "simulate": ["simulate", "--symbols", os.path.join(world, "symbols.dat"), "--rules",
                         os.path.join(world, "rules.dat"), "--state", os.path.join(world, "state3.dat"),
                         "--steps", "20", "--seed", "1", "--out", os.path.join(out, "sim.dat")],
            "experiment (rules world)": ["experiment", "--world", "rules:" + ",".join(
                os.path.join(world, f) for f in ("symbols.dat", "rules.dat", "state3.dat")), "--settings", "batch+exact",
                "--runs", "1", "--steps", "5", "--out", os.path.join(out, "exp")],
            "sweep (one process)": ["sweep", "--spec", os.path.join(source, "data", "sweeps", "ci.json"), "--out",
                                    os.path.join(out, "sweep"), "--no-mpi", "--jobs", "1"],
        }
        # What each of these must load (its part) and must not (the others).
        heavy = {
            "render": (["render", "--scenario", "thesis", "--width", "64", "--height", "64", "--out",
                        os.path.join(out, "f.png")], {"renderer", "desk physics"}),
            "serve --routes": (["serve", "--routes"], {"server"}),
            "world": (["world", "--scenario", "thesis", "--steps", "1", "--out", os.path.join(out, "w")],
                      {"desk physics"}),
        }
        # `sweep --mpi` (a singleton MPI job) where the build has the MPI module.
        if os.path.exists(os.path.join(os.path.dirname(os.path.abspath(rulelab)), "librulelab_mpi.so")):
            heavy["sweep --mpi"] = (["sweep", "--spec", os.path.join(source, "data", "sweeps", "ci.json"), "--out",
                                     os.path.join(out, "sweep_mpi"), "--mpi", "--jobs", "1"], {"MPI"})
        runs = {name: (args, set()) for name, args in light.items()}
        runs.update(heavy)
        for name, (args, parts) in runs.items():
            names, code = loaded(rulelab, args, source)
            if code != 0:
                failures.append(f"rulelab {name}: exit code {code}")
                continue
            for part, libraries in HEAVY.items():
                found = sorted(n for n in names if any(n.startswith(lib) for lib in libraries))
                if part in parts and not found:
                    failures.append(f"rulelab {name} did not load the {part}'s libraries {libraries}: "
                                    f"the check cannot see them (loaded: {sorted(names)})")
                if part not in parts and found:
                    failures.append(f"rulelab {name} loaded {found}, which only the {part} needs")
            print(f"rulelab {name}: {len(names)} libraries")
    for failure in failures:
        print("FAIL: " + failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
