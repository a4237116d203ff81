"""What the record's claims are made of: reading runs.csv rows, the tables' number
format, and the rules that decide a claim (a trend, no trend, a sign test, Fisher's
test), each printing the words of its rule beside the numbers it gave."""
import math

from stats import fisher_two_sided, kendall, kendall_strata, sign_test

ALPHA = 0.05
HIGH = 0.8  # "most runs": at least 24 of 30 (or 8 of 10), as in readings/README.md
MIN_RUNS = 3  # "no trend" and "no change" do not hold on fewer runs than this (no data is no evidence)


def num(r, c):
    v = r.get(c, "")
    return float(v) if v not in ("", None) else None


def matches(r, where):
    """r's keys equal `where`'s values: numbers compared as numbers, text (a label, a preset) as text."""
    return all((r[k] == v) if isinstance(v, str) else (float(r[k]) == v) for k, v in where.items())


def values(runs, column, **where):
    out = []
    for r in runs:
        if matches(r, where):
            v = num(r, column)
            if v is not None:
                out.append(v)
    return out


def pairs(runs, x, y, **where):
    xs, ys = [], []
    for r in runs:
        if matches(r, where):
            v = num(r, y)
            if v is not None:
                xs.append(float(r[x]))
                ys.append(v)
    return xs, ys


def levels(runs, key):
    """The values of `key` in runs, sorted: numbers when every value is one, else text."""
    vs = {r[key] for r in runs}
    try:
        return sorted(float(v) for v in vs)
    except ValueError:
        return sorted(vs)


def g(v):
    """A value as the tables print it."""
    if v is None:
        return "-"
    if v == int(v) and abs(v) < 1e6:
        return str(int(v))
    return f"{v:.3g}" if abs(v) < 1000 else f"{v:,.0f}"


def pv(p):
    return f"{p:.2g}"


def mean_text(v, spec):
    """The mean of v in the format spec, or "-" when v is empty."""
    return format(sum(v) / len(v), spec) if v else "-"


def sd(v):
    """The sample standard deviation (n - 1), or None for fewer than 2 values."""
    if len(v) < 2:
        return None
    m = sum(v) / len(v)
    return math.sqrt(sum((a - m) ** 2 for a in v) / (len(v) - 1))


def mean_sd(v):
    if not v:
        return "-"
    m = sum(v) / len(v)
    if len(v) < 2:
        return f"{m:.2f}"
    return f"{m:.2f} ± {sd(v):.2f}"


def share(runs, column, **where):
    v = values(runs, column, **where)
    return int(sum(v)), len(v)


# ------------------------------------------------------------------ tests as claims

class Claim:
    """One statement of the thesis, the rule that decides it, and what the data gave."""

    def __init__(self, figure, words, rule, ours, holds):
        self.figure, self.words, self.rule, self.ours, self.holds = figure, words, rule, ours, holds

    def row(self):
        return f"| {self.figure} | {self.words} | {self.rule} | {self.ours} | {'holds' if self.holds else '**no**'} |"


def _strata(runs, x, y, within, where):
    """(x, y) pairs per level of `within` (one stratum when None)."""
    keys = levels(runs, within) if within else [None]
    out = []
    for k in keys:
        w = dict(where)
        if within:
            w[within] = k
        out.append(pairs(runs, x, y, **w))
    return out


NAMES = {"robots": "swarm size", "noise.level": "noise", "low_beta": "lower beta", "mid_beta": "middle beta",
         "pref_beta": "preferred beta", "radial_preset": "topology", "speed_ratio": "speed ratio",
         "turn_rate": "turn rate"}


def _rule_words(x, y, within, where):
    cond = ", ".join(f"{k} {g(v)}" for k, v in where.items())
    scope = [f"within each {NAMES.get(within, within)}"] if within else []
    if cond:
        scope.append(cond)
    return f"Kendall tau of {y} against {x}" + (f" ({'; '.join(scope)})" if scope else "")


def _kendall_claim(runs, x, y, sign, within, where):
    """Kendall's test of y against x within strata: (tau, p, runs counted, the rule's words)."""
    st = _strata(runs, x, y, within, where)
    tau, p = kendall_strata(st)
    words = f"{_rule_words(x, y, within, where)} {'> 0' if sign > 0 else '< 0'}"
    return tau, p, sum(len(a) for a, _ in st), words


def trend(runs, x, y, sign, claim_words, figure, within=None, over="", **where):
    """Holds when Kendall's tau of y against x (within strata) has the sign and p < ALPHA.
    `over` names the subset of runs given, when it is one ("over cadence 50-150")."""
    tau, p, n, words = _kendall_claim(runs, x, y, sign, within, where)
    rule = f"{over + ', ' if over else ''}{words}, p < {ALPHA}"
    return Claim(figure, claim_words, rule, f"tau {tau:+.2f}, p {pv(p)}, {n} runs", tau * sign > 0 and p < ALPHA)


def no_trend(runs, x, y, sign, claim_words, figure, within=None, over="", **where):
    """Holds when there is no trend of the sign: not (tau has the sign and p < ALPHA)."""
    tau, p, n, words = _kendall_claim(runs, x, y, sign, within, where)
    rule = f"no {'rise' if sign > 0 else 'fall'}{' ' + over if over else ''}: not ({words} with p < {ALPHA})"
    return Claim(figure, claim_words, rule, f"tau {tau:+.2f}, p {pv(p)}, {n} runs",
                 n >= MIN_RUNS and not (tau * sign > 0 and p < ALPHA))


def verdict(claims):
    held = sum(c.holds for c in claims)
    return "reproduced" if held == len(claims) else "not reproduced" if held == 0 else "partly"


def claims_table(claims):
    lines = ["| figure | the thesis says | holds when | ours | |", "|---|---|---|---|---|"]
    return lines + [c.row() for c in claims]


def no_difference(runs, x, y, claim_words, figure, within=None, over="", **where):
    """Holds when y does not change with x either way: Kendall's two-sided p >= ALPHA."""
    st = _strata(runs, x, y, within, where)
    tau, p = kendall_strata(st)
    n = sum(len(a) for a, _ in st)
    rule = f"{over + ', ' if over else ''}no change: {_rule_words(x, y, within, where)} with p >= {ALPHA}"
    return Claim(figure, claim_words, rule, f"tau {tau:+.2f}, p {pv(p)}, {n} runs", n >= MIN_RUNS and p >= ALPHA)


def paired_counts(runs, a, b, **where):
    """(runs with a < b, runs with a > b) among those matching `where`; ties and missing values left out."""
    lo = hi = 0
    for r in runs:
        if matches(r, where):
            va, vb = num(r, a), num(r, b)
            if va is None or vb is None or va == vb:
                continue
            lo, hi = lo + (va < vb), hi + (va > vb)
    return lo, hi


def below(runs, a, b, claim_words, figure, over="", **where):
    """Holds when a < b in significantly more runs than a > b (paired; two-sided sign test, p < ALPHA)."""
    lo, hi = paired_counts(runs, a, b, **where)
    p = sign_test(lo, lo + hi)
    cond = ", ".join(f"{k} {v if isinstance(v, str) else g(v)}" for k, v in where.items())
    scope = "; ".join(s for s in (over, cond) if s)
    rule = f"{a} < {b} in more runs than not{' (' + scope + ')' if scope else ''}, sign test p < {ALPHA}"
    return Claim(figure, claim_words, rule, f"{lo} of {lo + hi} runs, p {pv(p)}", lo > hi and p < ALPHA)


def beyond(runs, column, threshold, claim_words, figure, words, above=True, note=""):
    """Holds when column > threshold (above) or <= threshold (not above) in significantly more runs
    than not (two-sided sign test, p < ALPHA). `note` explains the comparison in the rule's words."""
    v = values(runs, column)
    k = sum(1 for x in v if (x > threshold) == above)
    p = sign_test(k, len(v))
    rule = (f"{column} {'>' if above else '<='} {g(threshold)}{note} in more runs than not ({words}), "
            f"sign test p < {ALPHA}")
    return Claim(figure, claim_words, rule, f"{k} of {len(v)}, p {pv(p)}", k > len(v) - k and p < ALPHA)


def fewer(runs_a, runs_b, column, claim_words, figure, words_a, words_b):
    """Holds when the share of column == 1 is lower in runs_a than in runs_b (Fisher, p < ALPHA)."""
    ka, na = share(runs_a, column)
    kb, nb = share(runs_b, column)
    p = fisher_two_sided(ka, na, kb, nb) if na and nb else 1.0
    rule = f"{column} lower in {words_a} than in {words_b}, Fisher p < {ALPHA}"
    return Claim(figure, claim_words, rule, f"{words_a}: {ka}/{na}, {words_b}: {kb}/{nb}, p {pv(p)}",
                 na > 0 and nb > 0 and ka / na < kb / nb and p < ALPHA)


def most(runs, column, claim_words, figure, words, high=HIGH):
    """Holds when column == 1 in at least `high` of the runs."""
    k, n = share(runs, column)
    return Claim(figure, claim_words, f"{column} in at least {high:.0%} of the runs ({words})", f"{k}/{n}",
                 n > 0 and k >= high * n)


def few(runs, column, claim_words, figure, words):
    """Holds when column == 1 in under half of the runs."""
    k, n = share(runs, column)
    return Claim(figure, claim_words, f"{column} in under half of the runs ({words})", f"{k}/{n}", n > 0 and k < n / 2)


def ordered(cells, claim_words, figure, rule_words):
    """cells: [(name, [mean, mean, ...])]; holds when every cell's means rise strictly (a cell with a
    missing mean fails)."""
    bad = [n for n, ms in cells if any(m is None for m in ms) or any(a >= b for a, b in zip(ms, ms[1:]))]
    ours = f"{len(cells) - len(bad)} of {len(cells)} cells" + (f" (not: {', '.join(bad)})" if bad else "")
    return Claim(figure, claim_words, rule_words, ours, bool(cells) and not bad)


def mean(v):
    return sum(v) / len(v) if v else None


def with_column(runs, name, fn):
    """Copies of runs with one more column, fn(row) (None: empty)."""
    out = []
    for r in runs:
        v = fn(r)
        out.append(dict(r, **{name: "" if v is None else repr(v)}))
    return out


def connected_only(runs):
    """Runs connected at the end: the thesis's "only runs that finish with a connected swarm"."""
    return [r for r in runs if r.get("connected_final") == "1"]


def _cell_name(k, v):
    return v if isinstance(v, str) else g(v)


def cell_table(runs, keys, measures, heads=None, connected=True):
    """One row per cell (every combination of the keys' levels that has runs): connected at the end
    of the runs, then mean ± sd of each measure over the runs connected at the end (all runs when
    connected is False). heads: the measures' column titles."""
    import itertools
    heads = heads or measures
    which = "runs connected at the end" if connected else "runs"
    lines = ["| " + " | ".join(NAMES.get(k, k) for k in keys) + " | connected at the end | " + " | ".join(heads) + " |",
             "|" + "---|" * (len(keys) + 1 + len(measures))]
    for combo in itertools.product(*(levels(runs, k) for k in keys)):
        where = dict(zip(keys, combo))
        rs = [r for r in runs if matches(r, where)]
        if not rs:
            continue
        k, n = share(rs, "connected_final")
        pool = connected_only(rs) if connected else rs
        cells = [mean_sd(values(pool, m)) for m in measures]
        lines.append("| " + " | ".join(_cell_name(a, b) for a, b in where.items()) + f" | {k}/{n} | " + " | ".join(cells) + " |")
    return lines + ["", f"(means ± sd over the {which}.)"]
