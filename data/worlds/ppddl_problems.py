#!/usr/bin/env python3
"""Writes the problem files p01.pddl, p02.pddl, ... of rulelab's three PPDDL worlds.

    python3 data/worlds/ppddl_problems.py     (from the repository root)

The files are committed; this script says how they were made and makes them again, byte for
byte (Python's random with a fixed seed per problem).
"""
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))


def towers(rng, blocks):
    """A random configuration: the blocks shuffled into a random number of towers."""
    order = blocks[:]
    rng.shuffle(order)
    result, tower = [], []
    for b in order:
        tower.append(b)
        if rng.random() < 0.4:
            result.append(tower)
            tower = []
    if tower:
        result.append(tower)
    return result  # each tower bottom first


def wrap(items, indent="    "):
    lines, line = [], indent
    for item in items:
        if len(line) + len(item) + 1 > 96 and line.strip():
            lines.append(line.rstrip())
            line = indent
        line += item + " "
    lines.append(line.rstrip())
    return "\n".join(lines)


def write(world, name, text):
    with open(os.path.join(HERE, world, name), "w") as f:
        f.write(text)


def write_problem(world, k, comment, objects, init, goal):
    """p<k>.pddl of `world`: objects, :init atoms, the goal, goal reward 1."""
    write(world, "p%02d.pddl" % k,
          "; %s Written by data/worlds/ppddl_problems.py.\n"
          "(define (problem %s-p%02d)\n"
          "  (:domain %s)\n"
          "  (:objects%s)\n"
          "  (:init\n%s)\n"
          "  (:goal %s)\n"
          "  (:goal-reward 1)\n"
          "  (:metric maximize (reward)))\n"
          % (comment, world, k, world, objects, wrap(init), goal))


def exploding_blocksworld():
    for k, n in enumerate([3, 4, 5, 6], start=1):
        rng = random.Random(1000 + k)
        blocks = ["b%d" % i for i in range(1, n + 1)]
        init = ["(hand-empty)"]
        for t in towers(rng, blocks):
            init.append("(on-table %s)" % t[0])
            init += ["(on %s %s)" % (a, b) for b, a in zip(t, t[1:])]
            init.append("(clear %s)" % t[-1])
        goal = []
        for t in towers(rng, blocks):
            if len(t) > 1:
                goal += ["(on %s %s)" % (a, b) for b, a in zip(t, t[1:])]
        if not goal:
            goal = ["(on %s %s)" % (blocks[0], blocks[1])]
        write_problem("exploding-blocksworld", k, "%d blocks." % n, " %s - block" % " ".join(blocks), init,
                      "(and %s)" % " ".join(goal))


def triangle_tireworld():
    for k in [1, 2, 3]:
        n = 2 * k + 1  # locations on a side
        loc = lambda r, c: "l-%d-%d" % (r, c)
        cells = [(r, c) for r in range(1, n + 1) for c in range(1, n - r + 2)]
        exists = set(cells)
        roads, spares = [], []
        for r, c in cells:
            for dr, dc in [(0, 1), (1, 0), (-1, 1)]:  # along a row, up, down to the right
                if (r + dr, c + dc) in exists and not (dr == 0 and r > 1):
                    roads.append("(road %s %s)" % (loc(r, c), loc(r + dr, c + dc)))
            if r > 1 and (c == 1 or r + c == n + 1):
                spares.append("(spare-in %s)" % loc(r, c))
        init = ["(vehicle-at %s)" % loc(1, 1)] + roads + spares
        write_problem("triangle-tireworld", k, "A triangle of %d locations on a side (%d in all)." % (n, len(cells)),
                      "\n%s - location" % wrap([loc(r, c) for r, c in cells]), init, "(vehicle-at %s)" % loc(1, n))


def slippery_gripper():
    for k, n in enumerate([3, 4, 6], start=1):
        rng = random.Random(2000 + k)
        blocks = ["b%d" % i for i in range(1, n + 1)]
        init = []
        for t in towers(rng, blocks):
            init.append("(on %s table)" % t[0])
            init += ["(on %s %s)" % (a, b) for b, a in zip(t, t[1:])]
        pick = blocks[:]
        rng.shuffle(pick)
        top, below = pick[0], pick[1]
        goal = ["(on %s %s)" % (top, below), "(painted %s)" % top]
        write_problem("slippery-gripper", k, "%d blocks on the table." % n, " %s - block" % " ".join(blocks), init,
                      "(and %s)" % " ".join(goal))


if __name__ == "__main__":
    exploding_blocksworld()
    triangle_tireworld()
    slippery_gripper()
