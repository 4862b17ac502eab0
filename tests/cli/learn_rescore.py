"""`rulelab learn` checked independently of its own output (issue 14).

- The rules it writes, scored again by `rulelab score` (ScoreRuleSet, which scores experience
  by experience, not the search's per-rule decomposition), give the score it printed.
- On data whose optimum is clear by hand the score is that optimum: four grabs of a clear
  block off the table, all lifted. The best rule set is one rule, grab(X) : on(X Y) (or
  table(Y)) with the one outcome inhand(X) -on(X Y): 1 context + 2 outcome literals, penalty
  0.5 * 3 = 1.5. The exact probability fit with the noise floor f = 1e-6 gives the outcome
  1 - f and the noise f, so each experience has likelihood 1 - f + f * p_min (p_min = 1e-10),
  and the score is -1.5 + 4 ln(1 - f + f * 1e-10) = -1.5000040000019996.
- Under --rule-language prada the rules file is one libPRADA reads (no warning), and the
  desktop score beats libPRADA's best seed (-59.680741, data/libprada/README.md); under the
  extended language the rules libPRADA cannot read are named in a warning.
Run by CTest with RULELAB (the binary) and RULELAB_SOURCE_DIR set.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

RULELAB = os.environ["RULELAB"]
SOURCE = os.environ["RULELAB_SOURCE_DIR"]
DESKTOP = os.path.join(SOURCE, "data", "libprada", "desktop")
failures = []


def run(args):
    p = subprocess.run([RULELAB] + args, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"rulelab {' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return p


def check(ok, what):
    if not ok:
        failures.append(what)
    print(("ok   " if ok else "FAIL ") + what)


def learn_and_rescore(name, symbols, data, extra):
    out = os.path.join(tmp, name + ".dat")
    learned = run(["learn", "--symbols", symbols, "--data", data, "--out", out, "--json"] + extra)
    score = json.loads(learned.stdout)["score"]
    score_args = []
    for flag in ("--p-min", "--p-min-default"):
        if flag in extra:
            score_args += [flag, extra[extra.index(flag) + 1]]
    rescored = json.loads(run(["score", "--symbols", symbols, "--data", data, "--rules", out, "--json"]
                              + score_args).stdout)["score"]
    check(math.isclose(score, rescored, rel_tol=1e-12, abs_tol=1e-12),
          f"{name}: learned score {score!r} equals the written rules' score {rescored!r}")
    return score, learned.stderr


with tempfile.TemporaryDirectory() as tmp:
    symbols = os.path.join(DESKTOP, "symbols.dat")
    data = os.path.join(DESKTOP, "data.dat")
    grab4 = os.path.join(SOURCE, "tests", "cli", "data", "grab4.dat")
    expected = -1.5 + 4 * math.log(1 - 1e-6 + 1e-6 * 1e-10)
    for language in ("extended", "prada"):
        score, _ = learn_and_rescore("grab4-" + language, symbols, grab4, ["--rule-language", language])
        check(math.isclose(score, expected, rel_tol=0, abs_tol=1e-12),
              f"grab4 ({language}): score {score!r} is the optimum derived by hand {expected!r}")
    for p_min, p_min_default, libprada_best in (("1e-10", "1e-11", -59.680741), ("1e-8", "1e-9", -50.470400)):
        extra = ["--seed", "1", "--p-min", p_min, "--p-min-default", p_min_default]
        score, warnings = learn_and_rescore("desktop-prada-" + p_min, symbols, data, extra + ["--rule-language", "prada"])
        check("libPRADA cannot read" not in warnings, f"desktop prada {p_min}: no reader warning ({warnings.strip()!r})")
        check(score > libprada_best, f"desktop prada {p_min}: {score} beats libPRADA's best seed {libprada_best}")
        score, warnings = learn_and_rescore("desktop-extended-" + p_min, symbols, data, extra)
        check("libPRADA cannot read rule #" in warnings and "negated" in warnings,
              f"desktop extended {p_min}: the rules libPRADA cannot read are named ({warnings.strip()[:120]!r}...)")

if failures:
    print(f"{len(failures)} check(s) failed", file=sys.stderr)
    sys.exit(1)
