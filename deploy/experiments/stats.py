"""The record's statistics, in the standard library only (no SciPy on a fresh machine).

  fisher_two_sided(k1, n1, k2, n2)   Fisher's exact test, two-sided: the sum of the
                                     tables no likelier than the one seen
  kendall(x, y)                      Kendall's tau-b and its two-sided p (normal
                                     approximation with the tie-corrected variance)
  chi_square_uniform(counts)         Pearson's chi-square test that counts share one
                                     probability (k - 1 degrees of freedom)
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


def _upper_gamma_q(a, x):
    """The regularised upper incomplete gamma function Q(a, x) (series below a + 1, continued fraction
    above it, as in Numerical Recipes' gammq)."""
    if x <= 0:
        return 1.0
    gln = math.lgamma(a)
    if x < a + 1:
        term = total = 1.0 / a
        ap = a
        for _ in range(10000):
            ap += 1
            term *= x / ap
            total += term
            if abs(term) < abs(total) * 1e-15:
                break
        return max(0.0, 1.0 - total * math.exp(-x + a * math.log(x) - gln))
    b = x + 1 - a
    c, d = 1.0 / 1e-300, 1.0 / b
    h = d
    for i in range(1, 10000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1.0 / d
        delta = d * c
        h *= delta
        if abs(delta - 1) < 1e-15:
            break
    return math.exp(-x + a * math.log(x) - gln) * h


def chi_square_uniform(counts):
    """(chi-square, p) of Pearson's test that every category is equally likely; (0.0, 1.0) with fewer
    than 2 categories or no count."""
    k, n = len(counts), sum(counts)
    if k < 2 or n == 0:
        return 0.0, 1.0
    e = n / k
    chi2 = sum((c - e) ** 2 / e for c in counts)
    return chi2, _upper_gamma_q((k - 1) / 2, chi2 / 2)
