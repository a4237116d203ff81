#!/usr/bin/env python3
"""What happened before a split: the satellite and its partners' states, from a run
recorded every 10 steps.

  swarm_floor deploy/scenarios/default.yaml --seed S --steps T --set sample_interval=10 --out DIR
  forensics.py DIR T...     (T: the run's disconnected_at from runs.csv)

Prints, for the last connected sample before T, the robots split off first, the
robots they were linked to, and each one's states from 1,500 steps before to 200
after (F forward, B back, R random, S spin, V reverse, E escape, X stop; +N: steps
after the last connected sample)."""
import collections
import csv
import sys


def components(p, r2):
    ids, seen, out = list(p), set(), []
    for i in ids:
        if i in seen:
            continue
        seen.add(i)
        todo, c = [i], []
        while todo:
            a = todo.pop()
            c.append(a)
            for b in ids:
                if b not in seen and (p[a][0] - p[b][0]) ** 2 + (p[a][1] - p[b][1]) ** 2 <= r2:
                    seen.add(b)
                    todo.append(b)
        out.append(c)
    return sorted(out, key=len)


def main(run, declared, comm_range=40.0):
    by = collections.defaultdict(dict)
    with open(f"{run}/poses.csv", newline="") as f:
        for r in csv.DictReader(f):
            by[int(r["step"])][int(r["robot"])] = (float(r["x"]), float(r["y"]), int(r["state"]))
    steps = sorted(by)
    r2 = comm_range ** 2
    last = max(s for s in steps if s <= declared and len(components(by[s], r2)) == 1)
    after = [s for s in steps if s > last]
    split = components(by[after[0]], r2) if after else []
    sat = split[0] if len(split) > 1 else []
    p = by[last]
    partners = sorted({b for s in sat for b in p if b not in sat and
                       (p[s][0] - p[b][0]) ** 2 + (p[s][1] - p[b][1]) ** 2 <= r2})

    def seq(r):
        out, prev = [], None
        for st in steps:
            if last - 1500 <= st <= last + 200:
                s = by[st][r][2]
                if s != prev:
                    out.append(f"{st - last:+d}:{'FBRSVEX'[s]}")
                    prev = s
        return " ".join(out)

    print(f"{run}: split after step {last} (declared {declared}); split off {sat}, linked to {partners}")
    for s in sat:
        print(f"  split off {s}: {seq(s)}")
    for q in partners:
        print(f"  partner {q}: {seq(q)}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1], int(sys.argv[2]))
