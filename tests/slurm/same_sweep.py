#!/usr/bin/env python3
"""Two sweep folders hold the same results: results.csv, cells.csv and
sweep.sqlite equal, apart from wall times (results.csv's wall_s, cells.csv's
wall_s_* columns, the runs table's wall_s) and row order in sweep.sqlite.
Usage: same_sweep.py DIR_A DIR_B. Exit 0 equal, 1 (one line saying where) not."""
import csv
import sqlite3
import sys


def table(path, drop):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if not drop(name)]
    return [[r[i] for i in keep] for r in rows]


def db(path):
    con = sqlite3.connect(path)
    out = {}
    for (name,) in con.execute("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name"):
        cols = [r[1] for r in con.execute(f"PRAGMA table_info({name})") if r[1] != "wall_s"]
        q = ", ".join(f'"{c}"' for c in cols)
        out[name] = (sorted(cols), sorted(con.execute(f"SELECT {q} FROM {name}").fetchall(), key=repr))
    con.close()
    return out


def main():
    a, b = sys.argv[1], sys.argv[2]
    checks = [
        ("results.csv", lambda n: n == "wall_s"),
        ("cells.csv", lambda n: n.startswith("wall_s")),
    ]
    sizes = {}
    for name, drop in checks:
        ta, tb = table(f"{a}/{name}", drop), table(f"{b}/{name}", drop)
        if ta != tb:
            for i, (ra, rb) in enumerate(zip(ta, tb)):
                if ra != rb:
                    print(f"{name} differs at row {i}: {ra} vs {rb}")
                    return 1
            print(f"{name} differs: {len(ta)} rows vs {len(tb)}")
            return 1
        if len(ta) < 2:
            print(f"{name}: no rows")
            return 1
        sizes[name] = len(ta) - 1
    da, dbb = db(f"{a}/sweep.sqlite"), db(f"{b}/sweep.sqlite")
    if sorted(da) != sorted(dbb):
        print(f"sweep.sqlite: tables {sorted(da)} vs {sorted(dbb)}")
        return 1
    for t in da:
        if da[t] != dbb[t]:
            print(f"sweep.sqlite: table {t} differs ({len(da[t][1])} rows vs {len(dbb[t][1])})")
            return 1
    print(f"same: results.csv {sizes['results.csv']} runs, cells.csv {sizes['cells.csv']} cells, sweep.sqlite {', '.join(f'{t} {len(v[1])} rows' for t, v in sorted(da.items()))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
