#!/usr/bin/env python3
"""The walls between the project's folders: every #include of a file of the
tree must be allowed by the table below, or the check fails with one line per
crossing (file:line, what it includes, the rule) and exit 1.

Run by .ci/run and by ctest (include_walls_test; include_walls_self_test plants
a crossing and expects it caught). Usage: check_includes.py [--root DIR] [--self-test]

The table: a folder (its files and subfolders, the longest folder named wins)
and the folders it may include besides its own. A folder of C++ code that no
row names fails the check: a new folder gets its row here. The rules:
- a core (a pure folder: no DDS, no processes, no files of a run) includes only
  cores: idl/common, deploy/scenario, */core, the pure libraries of deploy;
- an edge (*/dds, a process's main) includes its own core and the cores and
  edges of the wire (idl/dds), never another process's folder;
- tests/ may include anything.
KNOWN lists the crossings of today's tree that are still to be removed, each
with its reason; a crossing that goes away must leave KNOWN too (else the
check fails: a stale entry).
"""
import os
import re
import subprocess
import sys
import tempfile

CORES = ["idl/common", "deploy/scenario"]
RULES = {
    # the wire and the pure libraries everyone shares
    "idl/common": [],
    "idl/dds": ["idl/common"],
    "deploy/scenario": ["idl/common"],
    # the world: a pure core, a DDS edge, a main
    "world_server/core": CORES,
    "world_server/dds": CORES + ["world_server/core", "idl/dds"],
    "world_server/main.cpp": CORES + ["world_server/core", "world_server/dds", "idl/dds"],
    # the monitor
    "monitor/core": CORES,
    "monitor/dds": CORES + ["monitor/core", "idl/dds"],
    "monitor/main.cpp": CORES + ["monitor/core", "monitor/dds", "idl/dds"],
    "monitor/watch_main.cpp": CORES + ["monitor/core", "monitor/dds", "idl/dds"],
    # the agent and its SDK
    "robot_agent/core": CORES,
    # robot_agent/dds/agent_main.cpp: the fork server's loop (deploy/process/fork_server.hpp)
    "robot_agent/dds": CORES + ["robot_agent/core", "idl/dds", "deploy/process"],
    "robot_agent/sdk": CORES + ["robot_agent/core", "robot_agent/dds", "idl/dds"],
    "robot_agent/examples": CORES + ["robot_agent/sdk", "robot_agent/core"],
    "robot_agent/main.cpp": CORES + ["robot_agent/core", "robot_agent/dds"],
    # the tools of deploy/: the launcher's binary `swarm` dispatches to sweep and evolve
    "deploy/process": CORES,  # child processes for every tool: spawn, reap, pool, capture
    "deploy/evolve": CORES + ["deploy/process"],
    "deploy/sweep": CORES + ["deploy/process", "monitor/core"],  # measures and windows name metrics.csv's columns
    # the live view draws the delivered graph's components with the monitor's own pure function
    "deploy/view": CORES + ["idl/dds", "monitor/core"],
    "deploy/launcher": CORES + ["idl/dds", "deploy/evolve", "deploy/sweep", "deploy/placement", "deploy/process"],
    # where the launcher's agents go (SSH, Slurm, local): part of the launcher's binary
    "deploy/placement": CORES + ["idl/dds", "deploy/launcher", "deploy/process"],
    "deploy/export": [],
    "deploy/report": [],
    "deploy/python": [],
    "deploy/experiments": [],
    "deploy/netns": [],
    # tests and benchmarks reach into everything
    "tests": None,
}

# (including file, included folder): why it is still there.
KNOWN = {
}

ROOTS = ["", "deploy", "idl/common", "idl"]  # the include roots of the build, in order
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
SOURCE = (".cpp", ".hpp", ".h", ".c", ".cc")


def rule_of(path):
    """The longest row of RULES that holds path, or None."""
    best = None
    for folder in RULES:
        if path == folder or path.startswith(folder + "/"):
            if best is None or len(folder) > len(best):
                best = folder
    return best


def resolve(root, including, name):
    """The tree path an include names (its own folder first, then the include roots), or None."""
    for base in [os.path.dirname(including)] + ROOTS:
        cand = os.path.normpath(os.path.join(base, name))
        if os.path.isfile(os.path.join(root, cand)):
            return cand
    return None


def sources(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "--cached", "--others", "--exclude-standard"],
                             capture_output=True, text=True, check=True).stdout.split("\n")
    except (OSError, subprocess.CalledProcessError):  # not a git checkout: every file but build folders'
        out = []
        for d, dirs, fs in os.walk(root):
            dirs[:] = [x for x in dirs if not x.startswith(("build", ".")) and x != "node_modules"]
            out += [os.path.relpath(os.path.join(d, f), root) for f in fs]
    return sorted(p for p in out if p.endswith(SOURCE) and "/node_modules/" not in p and os.path.isfile(os.path.join(root, p)))


def check(root):
    """The problems of the tree at root, one line each."""
    problems, seen_known = [], set()
    for path in sources(root):
        row = rule_of(path)
        if row is None:
            problems.append(f"{path}: no row of .ci/check_includes.py RULES holds this folder (add one)")
            continue
        allowed = RULES[row]
        if allowed is None:
            continue
        with open(os.path.join(root, path), errors="replace") as f:
            text = f.read()
        for m in INCLUDE.finditer(text):
            target = resolve(root, path, m.group(1))
            if target is None:
                continue  # a system or generated header
            target_row = rule_of(target) or target
            if target_row == row or any(target_row == a or target_row.startswith(a + "/") for a in allowed):
                continue
            folder = "/".join(target.split("/")[:2])
            if (path, folder) in KNOWN:
                seen_known.add((path, folder))
                continue
            line = text.count("\n", 0, m.start()) + 1
            problems.append(f"{path}:{line}: includes {target} ({target_row}), which {row} may not include "
                            f"(allowed: {', '.join(allowed) or 'nothing outside itself'})")
    for k in sorted(set(KNOWN) - seen_known):
        problems.append(f".ci/check_includes.py: KNOWN {k[0]} -> {k[1]} no longer happens: remove the entry")
    return problems


def self_test():
    """Plants a core that includes an edge and a folder without a row; both must be caught."""
    with tempfile.TemporaryDirectory() as d:
        def put(p, text):
            os.makedirs(os.path.dirname(os.path.join(d, p)), exist_ok=True)
            with open(os.path.join(d, p), "w") as f:
                f.write(text)
        put("world_server/core/a.cpp", '#include "world_server/dds/b.hpp"\n#include "scenario/s.hpp"\n')
        put("world_server/dds/b.hpp", "#pragma once\n")
        put("deploy/scenario/s.hpp", "#pragma once\n")
        put("monitor/dds/m.cpp", '#include "world_server/core/a.cpp"\n')
        put("deploy/newfolder/n.cpp", "int n;\n")
        for k in KNOWN:
            put(k[0], f'#include "{k[1]}/x.hpp"\n')
            put(k[1] + "/x.hpp", "#pragma once\n")
        problems = check(d)
        want = ["world_server/core/a.cpp:1: includes world_server/dds/b.hpp", "monitor/dds/m.cpp:1: includes world_server/core/a.cpp",
                "deploy/newfolder/n.cpp: no row"]
        missing = [w for w in want if not any(p.startswith(w) for p in problems)]
        extra = [p for p in problems if not any(p.startswith(w) for w in want)]
        if missing or extra:
            print("self-test failed: missing", missing, "unexpected", extra)
            return 1
    print("self-test: the planted crossings are caught")
    return 0


def main(argv):
    root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    if "--root" in argv:
        root = argv[argv.index("--root") + 1]
    if "--self-test" in argv:
        return self_test()
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"include walls: {len(problems)} crossing(s); see the table in .ci/check_includes.py")
        return 1
    print("include walls: every include is allowed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
