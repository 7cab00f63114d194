"""95 % intervals and paired tests for the study's report (scripts/plot_results.py).

stdlib only, and every resampling is seeded (random.Random(seed)), so the report is the same
on every run.

  wilson(k, n)                     Wilson score interval of a rate k / n
  boot_ci(xs)                      percentile bootstrap interval of a statistic (the mean)
  paired_boot_diff(pairs)          bootstrap interval of mean(x - y) over pairs (x, y),
                                   resampling pairs, or whole clusters of them
  newcombe_paired(a, b, c, d)      interval of p1 - p2 for paired rates (Newcombe 1998,
                                   method 10: Wilson-score based, no continuity correction)
  mcnemar_exact(b, c)              two-sided exact McNemar p-value (binomial on the
                                   discordant pairs)
"""
import math
import random

Z95 = 1.959963984540054
B = 2000      # bootstrap resamples
SEED = 1      # every interval's resampling starts from this seed


def wilson(k, n, z=Z95):
    """Wilson score interval of k successes in n trials; (nan, nan) for n = 0."""
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


def _percentile(sorted_xs, q):
    i = q * (len(sorted_xs) - 1)
    lo, hi = int(math.floor(i)), int(math.ceil(i))
    return sorted_xs[lo] + (sorted_xs[hi] - sorted_xs[lo]) * (i - lo)


def _mean(xs):
    return sum(xs) / len(xs)


def boot_ci(xs, stat=_mean, b=B, seed=SEED, level=0.95):
    """Percentile bootstrap interval of stat(xs); NaNs are dropped; (nan, nan) if empty."""
    xs = [x for x in xs if not math.isnan(x)]
    if not xs:
        return float("nan"), float("nan")
    if len(xs) == 1 or min(xs) == max(xs):
        return stat(xs), stat(xs)
    r = random.Random(seed)
    n = len(xs)
    reps = sorted(stat(r.choices(xs, k=n)) for _ in range(b))
    a = (1 - level) / 2
    return _percentile(reps, a), _percentile(reps, 1 - a)


def paired_boot_diff(pairs, clusters=None, b=B, seed=SEED, level=0.95):
    """(mean difference, lo, hi) of x - y over pairs [(x, y)], by a percentile bootstrap that
    resamples pairs, or whole clusters (clusters[i] names pair i's cluster: pairs that share
    a scene are resampled together)."""
    d = [x - y for x, y in pairs]
    if not d:
        return float("nan"), float("nan"), float("nan")
    m = _mean(d)
    groups = {}
    for i, v in enumerate(d):
        groups.setdefault(clusters[i] if clusters else i, []).append(v)
    g = list(groups.values())
    if len(g) == 1 or min(d) == max(d):
        return m, m, m
    r = random.Random(seed)
    reps = []
    for _ in range(b):
        tot = cnt = 0
        for grp in r.choices(g, k=len(g)):
            tot += sum(grp)
            cnt += len(grp)
        reps.append(tot / cnt)
    reps.sort()
    a = (1 - level) / 2
    return m, _percentile(reps, a), _percentile(reps, 1 - a)


def newcombe_paired(a, b, c, d, z=Z95):
    """(p1 - p2, lo, hi) for paired binary outcomes: a = both succeed, b = only the first,
    c = only the second, d = neither (Newcombe 1998, method 10)."""
    n = a + b + c + d
    if n == 0:
        return float("nan"), float("nan"), float("nan")
    p1, p2 = (a + b) / n, (a + c) / n
    l1, u1 = wilson(a + b, n, z)
    l2, u2 = wilson(a + c, n, z)
    den = (a + b) * (c + d) * (a + c) * (b + d)
    phi = (a * d - b * c) / math.sqrt(den) if den else 0.0
    theta = p1 - p2
    dl = math.sqrt(max(0.0, (p1 - l1) ** 2 - 2 * phi * (p1 - l1) * (u2 - p2) + (u2 - p2) ** 2))
    du = math.sqrt(max(0.0, (u1 - p1) ** 2 - 2 * phi * (u1 - p1) * (p2 - l2) + (p2 - l2) ** 2))
    return theta, max(-1.0, theta - dl), min(1.0, theta + du)


def mcnemar_exact(b, c):
    """Two-sided exact McNemar p-value: P(as or more unbalanced discordant pairs | p = 1/2)."""
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    # Integer arithmetic: 2.0 ** n overflows a float beyond n = 1023 discordant pairs.
    tail = sum(math.comb(n, i) for i in range(k + 1)) / (1 << n)
    return min(1.0, 2 * tail)
