#!/usr/bin/python3
"""Two runs.csv files hold the same rows (sorted by id and facility), column for column, timing
columns aside (wall_s, solve_ms_*: wall-clock figures of each host).
usage: compare_runs.py A/runs.csv B/runs.csv   exit 0 equal, 1 different."""
import csv
import sys

TIMING = {"wall_s", "solve_ms_median", "solve_ms_mean", "solve_ms_max", "solve_ms_min"}


def rows(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        return header, sorted((dict(zip(header, x)) for x in r), key=lambda d: (d["id"], d["facility"]))


def main(a, b):
    ha, ra = rows(a)
    hb, rb = rows(b)
    bad = []
    if ha != hb:
        bad.append(f"headers differ: {sorted(set(ha) ^ set(hb))}")
    if [(x["id"], x["facility"]) for x in ra] != [(x["id"], x["facility"]) for x in rb]:
        bad.append(f"row sets differ: {len(ra)} vs {len(rb)} rows")
    else:
        for x, y in zip(ra, rb):
            for k in ha:
                if k not in TIMING and x.get(k) != y.get(k):
                    bad.append(f"{x['id']} {k}: {x.get(k)!r} vs {y.get(k)!r}")
    for m in bad[:20]:
        print(f"compare_runs: {m}")
    print(f"compare_runs: {len(ra)} rows, {'equal' if not bad else f'{len(bad)} differences'} (timing columns aside)")
    return 1 if bad or not ra else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
