"""Statistics the report computes itself from runs.csv (everything else comes from summary.json)."""
import numpy as np


def average_ranks(x):
    """Ranks 1..n, ties share the mean of their ranks (what Spearman's rho needs)."""
    x = np.asarray(x, dtype=float)
    order = np.argsort(x, kind="mergesort")
    ranks = np.empty(len(x))
    i = 0
    while i < len(x):
        j = i
        while j + 1 < len(x) and x[order[j + 1]] == x[order[i]]:
            j += 1
        ranks[order[i:j + 1]] = (i + j) / 2.0 + 1.0
        i = j + 1
    return ranks


def spearman(x, y):
    """Spearman's rank correlation of paired samples; None with fewer than 3 pairs or a constant."""
    if len(x) != len(y):
        raise ValueError("x and y differ in length")
    if len(x) < 3:
        return None
    rx, ry = average_ranks(x), average_ranks(y)
    rx, ry = rx - rx.mean(), ry - ry.mean()
    den = float(np.sqrt((rx * rx).sum() * (ry * ry).sum()))
    if den == 0.0:
        return None
    return float((rx * ry).sum() / den)


def sensitivity(rows, dispersed, metrics):
    """One entry per (dispersed value, metric): rho over the rows where both are present, sorted by
    |rho| (largest first; undefined rho last), ties by name for a stable table."""
    out = []
    for d in dispersed:
        for m in metrics:
            pairs = [(r[d], r[m]) for r in rows if r.get(d) is not None and r.get(m) is not None]
            rho = spearman([p[0] for p in pairs], [p[1] for p in pairs]) if pairs else None
            out.append({"value": d[2:], "metric": m, "n": len(pairs), "rho": rho})
    out.sort(key=lambda e: (e["rho"] is None, -abs(e["rho"] or 0.0), e["value"], e["metric"]))
    return out


def median(xs):
    xs = [x for x in xs if x is not None]
    return float(np.median(xs)) if xs else None


def spearman_p(rho, n):
    """Two-sided p-value of Spearman's rho against no association (large-sample normal approximation:
    z = rho sqrt(n - 1)); None without a rho or below 10 pairs."""
    import math
    if rho is None or n < 10:
        return None
    z = abs(rho) * math.sqrt(n - 1)
    return math.erfc(z / math.sqrt(2.0))


def significant(ranking, alpha=0.05):
    """The entries of `ranking` whose p-value, Bonferroni-corrected for the number of tests, is below
    alpha: {'value', 'metric', 'n', 'rho', 'p', 'p_adjusted'}, strongest first."""
    tests = [e for e in ranking if e["rho"] is not None and e["n"] >= 10]
    out = []
    for e in tests:
        p = spearman_p(e["rho"], e["n"])
        pa = min(1.0, p * len(tests))
        if pa < alpha:
            out.append({**e, "p": p, "p_adjusted": pa})
    return out
