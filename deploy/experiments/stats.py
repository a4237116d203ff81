"""The record's statistics, in the standard library only (no SciPy on a fresh machine).

  fisher_two_sided(k1, n1, k2, n2)   Fisher's exact test, two-sided: the sum of the
                                     tables no likelier than the one seen
  kendall(x, y)                      Kendall's tau-b and its two-sided p (normal
                                     approximation with the tie-corrected variance)
"""
import math


def _log_choose(n, k):
    return math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1)


def fisher_two_sided(k1, n1, k2, n2):
    """p of Fisher's exact test that k1/n1 and k2/n2 share one success probability."""
    total_k = k1 + k2
    n = n1 + n2
    lo, hi = max(0, total_k - n2), min(total_k, n1)

    def logp(a):
        return _log_choose(n1, a) + _log_choose(n2, total_k - a) - _log_choose(n, total_k)

    seen = logp(k1)
    p = sum(math.exp(logp(a)) for a in range(lo, hi + 1) if logp(a) <= seen + 1e-9)
    return min(1.0, p)


def _ties(v):
    counts = {}
    for a in v:
        counts[a] = counts.get(a, 0) + 1
    return [t for t in counts.values() if t > 1]


def _kendall_parts(x, y):
    """S (concordant minus discordant pairs), its tie-corrected variance, and tau_b."""
    n = len(x)
    if n != len(y):
        raise ValueError("kendall: x and y differ in length")
    s = 0
    for i in range(n):
        xi, yi = x[i], y[i]
        for j in range(i + 1, n):
            dx, dy = x[j] - xi, y[j] - yi
            if dx and dy:
                s += 1 if (dx > 0) == (dy > 0) else -1
    tx, ty = _ties(x), _ties(y)
    n0 = n * (n - 1) / 2
    n1 = sum(t * (t - 1) / 2 for t in tx)
    n2 = sum(t * (t - 1) / 2 for t in ty)
    if n < 3 or n0 == n1 or n0 == n2:
        return 0, 0.0, 0.0, 0.0
    tau = s / math.sqrt((n0 - n1) * (n0 - n2))
    v0 = n * (n - 1) * (2 * n + 5)
    vt = sum(t * (t - 1) * (2 * t + 5) for t in tx)
    vu = sum(t * (t - 1) * (2 * t + 5) for t in ty)
    v1 = sum(t * (t - 1) for t in tx) * sum(t * (t - 1) for t in ty) / (2 * n * (n - 1))
    v2 = (sum(t * (t - 1) * (t - 2) for t in tx) * sum(t * (t - 1) * (t - 2) for t in ty)
          / (9 * n * (n - 1) * (n - 2)))
    return s, max(0.0, (v0 - vt - vu) / 18 + v1 + v2), tau, n0


def kendall(x, y):
    """(tau_b, p) of paired samples x, y; (0.0, 1.0) when either is constant or n < 3."""
    s, var, tau, _ = _kendall_parts(x, y)
    if var <= 0:
        return tau, 1.0
    return tau, math.erfc(abs(s / math.sqrt(var)) / math.sqrt(2))


def kendall_strata(strata):
    """Kendall's test within strata (e.g. beta against a measure within each swarm size):
    S and its variance summed over the strata, so that differences between strata do not
    count. strata: a list of (x, y). Returns (tau, p): tau the pair-weighted mean of
    the strata's tau_b, p two-sided."""
    s_sum, var_sum, tau_w, w = 0, 0.0, 0.0, 0.0
    for x, y in strata:
        s, var, tau, n0 = _kendall_parts(x, y)
        s_sum += s
        var_sum += var
        tau_w += tau * n0
        w += n0
    if var_sum <= 0 or w == 0:
        return 0.0, 1.0
    return tau_w / w, math.erfc(abs(s_sum / math.sqrt(var_sum)) / math.sqrt(2))


def sign_test(k, n):
    """Two-sided exact sign test: p of k or a count as far from n/2 among n fair coin tosses
    (1.0 when n = 0)."""
    if n == 0:
        return 1.0
    probs = [math.exp(_log_choose(n, a) - n * math.log(2)) for a in range(n + 1)]
    seen = probs[k]
    return min(1.0, sum(q for q in probs if q <= seen * (1 + 1e-9)))
