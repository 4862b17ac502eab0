#!/usr/bin/env python3
"""Checks every `#include "..."` of rulelab's sources against the layers.

Usage: tests/layers/include_check.py [--root DIR] [--doc FILE]     check the tree (exit 1 on a violation)
       tests/layers/include_check.py --self-test                   prove the check catches violations

The link enforces the layers only for non-inline code (cmake/layers.cmake); header-only code
would compile anywhere. So this script reads every source file under engine/, api/, server/,
render/, mpi/ and cli/ and fails, naming file:line, on an include that the table below does not allow.
It also fails when docs/architecture.md's table of folders and what each may use says otherwise
than ALLOWED, so that the document and the check cannot drift apart.
"""
import argparse
import os
import re
import sys
import tempfile

# What each source folder may include besides its own headers: the layers it may use, as
# folders. A folder's sources may include headers of exactly these folders, no others.
# The most specific folder a file lies in is the one that counts (engine/world/desk before
# engine/world).
ALLOWED = {
    "engine/core": [],
    "engine/logic": ["engine/core"],
    "engine/formats": ["engine/core", "engine/logic"],
    "engine/learn": ["engine/core", "engine/logic"],
    "engine/world": ["engine/core", "engine/logic", "engine/formats"],
    "engine/world/desk": ["engine/core", "engine/logic", "engine/formats", "engine/world"],
    "engine/worlds": ["engine/core", "engine/logic", "engine/formats", "engine/world", "engine/world/desk"],
    "engine/experiment": ["engine/core", "engine/logic", "engine/learn", "engine/world", "engine/plan"],
    "engine/plan": ["engine/core", "engine/logic", "engine/formats", "engine/learn", "engine/world"],
    "api": ["engine/core", "engine/logic", "engine/formats", "engine/learn", "engine/world", "engine/world/desk",
            "engine/worlds", "engine/experiment", "engine/plan"],
    "render": ["engine/core", "engine/logic", "engine/world"],
    "server": ["engine/core", "engine/logic", "engine/formats", "engine/learn", "engine/world", "engine/world/desk",
               "engine/worlds", "engine/experiment", "engine/plan", "api", "render"],
    "mpi": ["engine/core", "engine/experiment"],
    "cli": ["engine/core", "engine/logic", "engine/formats", "engine/learn", "engine/world", "engine/world/desk",
            "engine/worlds", "engine/experiment", "engine/plan", "api", "render", "server", "mpi"],
}

# Of some folders, other folders may include only these headers: what the programs that do
# not link the renderer (or the server, or Bullet) may see of it. Everything else there is
# private to its folder (and the tests).
PUBLIC_HEADERS = {
    "render": ["render/camera.h", "render/module.h", "render/options.h", "render/renderer_pool.h"],
    "server": ["server/module.h"],
}
PRIVATE_HEADERS = {
    # Bullet's side of the desk world: the desk world's own sources (and its tests and benchmark).
    "engine/world/desk/physics.h": "engine/world/desk",
}

SOURCE_FOLDERS = ["engine", "api", "server", "render", "mpi", "cli"]
SUFFIXES = (".h", ".hpp", ".cpp", ".cc")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def folder_of(path):
    """The most specific folder of ALLOWED that `path` (relative, with /) lies in, or None."""
    best = None
    for folder in ALLOWED:
        if path.startswith(folder + "/") and (best is None or len(folder) > len(best)):
            best = folder
    return best


def check_include(source_folder, header):
    """None when `source_folder` may include `header`, else why not."""
    target = folder_of(header)
    if target is None:
        return f'"{header}" is in no layer'
    if target == source_folder:
        return None
    if target not in ALLOWED[source_folder]:
        return f"{source_folder} may not use {target}"
    if target in PUBLIC_HEADERS and header not in PUBLIC_HEADERS[target]:
        return f'"{header}" is private to {target} (others may include {", ".join(PUBLIC_HEADERS[target])})'
    owner = PRIVATE_HEADERS.get(header)
    if owner is not None and source_folder != owner:
        return f'"{header}" is private to {owner}'
    return None


def check_tree(root):
    """Every violation under root, as 'file:line: #include "x": why'."""
    problems = []
    for top in SOURCE_FOLDERS:
        for directory, _, files in sorted(os.walk(os.path.join(root, top))):
            for name in sorted(files):
                if not name.endswith(SUFFIXES):
                    continue
                path = os.path.join(directory, name)
                relative = os.path.relpath(path, root).replace(os.sep, "/")
                source_folder = folder_of(relative)
                if source_folder is None:
                    problems.append(f"{relative}:1: the file is in no layer of tests/layers/include_check.py")
                    continue
                with open(path, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        match = INCLUDE.match(line)
                        if not match:
                            continue
                        why = check_include(source_folder, match.group(1))
                        if why:
                            problems.append(f'{relative}:{number}: #include "{match.group(1)}": {why}')
    return problems


def check_doc(doc):
    """The rows of the doc's table of layers (| `folder/` | `target` | may use |), compared with ALLOWED."""
    try:
        text = open(doc, encoding="utf-8").read()
    except OSError as e:
        return [f"{doc}: cannot read the architecture document: {e}"]
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not re.fullmatch(r"`[a-z_/]+/`", cells[0]):
            continue
        folder = cells[0].strip("`").rstrip("/")
        if folder in ALLOWED:
            uses = re.findall(r"`([a-z_/]+)/?`", cells[2])
            rows[folder] = sorted(u.rstrip("/") for u in uses)
    problems = []
    for folder, allowed in ALLOWED.items():
        if folder not in rows:
            problems.append(f"{doc}: the table of layers has no row for `{folder}/`")
        elif rows[folder] != sorted(allowed):
            problems.append(f"{doc}: the row of `{folder}/` says it may use {rows[folder] or 'nothing'}; "
                            f"tests/layers/include_check.py says {sorted(allowed) or 'nothing'}")
    return problems


def self_test():
    """The check must fail on each kind of violation and pass on allowed includes."""
    cases = {
        "engine/learn/bad.cpp": ('#include "engine/formats/prada_rules.h"\n', "engine/learn may not use engine/formats"),
        "engine/core/bad.h": ('#include "engine/logic/state.h"\n', "engine/core may not use engine/logic"),
        "api/bad.cpp": ('#include "server/app.h"\n', "api may not use server"),
        "server/bad.cpp": ('  #include "render/renderer.h"\n', "private to render"),
        "cli/bad.cpp": ('#include "server/session.h"\n', "private to server"),
        "engine/experiment/bad.cpp": ('#include "engine/world/desk/physics.h"\n', "engine/experiment may not use"),
        "api/bad2.cpp": ('#include "engine/world/desk/physics.h"\n', "private to engine/world/desk"),
        "render/bad.cpp": ('#include "nowhere/x.h"\n', "is in no layer"),
    }
    fine = {
        "engine/world/desk/good.cpp": '#include "engine/world/desk/physics.h"\n#include "engine/world/world.h"\n',
        "cli/good.cpp": '#include "server/module.h"\n#include "render/module.h"\n#include <vector>\n',
        "render/good.cpp": '#include "render/gl.h"\n#include "engine/world/scene.h"\n',
    }
    failures = []
    with tempfile.TemporaryDirectory() as root:
        def write(relative, text):
            os.makedirs(os.path.dirname(os.path.join(root, relative)), exist_ok=True)
            with open(os.path.join(root, relative), "w") as f:
                f.write("// a test file\n" + text)
        for relative, text in fine.items():
            write(relative, text)
        if check_tree(root):
            failures.append(f"allowed includes were reported: {check_tree(root)}")
        for relative, (text, why) in cases.items():
            write(relative, text)
            found = [p for p in check_tree(root) if p.startswith(relative + ":2:")]
            if len(found) != 1 or why not in found[0]:
                failures.append(f"{relative}: expected one problem at line 2 saying '{why}', got {found}")
            os.remove(os.path.join(root, relative))
        doc = os.path.join(root, "architecture.md")
        with open(doc, "w") as f:
            f.write("| folder | target | may use |\n|---|---|---|\n| `engine/core/` | `rulelab_core` | — |\n"
                    "| `engine/logic/` | `rulelab_logic` | `engine/core`, `engine/learn` |\n")
        problems = check_doc(doc)
        if not any("`engine/logic/` says it may use" in p for p in problems) or not any(
                "no row for `api/`" in p for p in problems):
            failures.append(f"a wrong table of layers was not reported: {problems}")
    for failure in failures:
        print("self-test: " + failure)
    print("self-test: " + ("FAILED" if failures else f"ok ({len(cases)} violations caught)"))
    return 1 if failures else 0


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=os.path.normpath(os.path.join(here, "..", "..")))
    parser.add_argument("--doc", help="the architecture document (default: ROOT/docs/architecture.md)")
    parser.add_argument("--self-test", action="store_true")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    problems = check_tree(args.root) + check_doc(args.doc or os.path.join(args.root, "docs", "architecture.md"))
    for problem in problems:
        print(problem)
    print(f"{len(problems)} forbidden include(s) or table difference(s)" if problems else "every include keeps to the layers")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
