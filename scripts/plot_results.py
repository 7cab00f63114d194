#!/usr/bin/python3
"""Turn the sweep's CSVs (scripts/sweep.py) into the study's figures and tables.

  scripts/plot_results.py                          # doc/results/csv -> doc/results/*.png
  scripts/plot_results.py --csv doc/results/csv_grid --out /tmp/grid_plots --prefix grid_

Figures (each only if its group's CSVs are there):
  fig1_L_steps_vs_success.png   the L: mean steps vs success rate, one point per (N_sim, K)
  fig2_letters_search.png       every letter at N_sim = K = 200: steps, success; grid/binary,
                                0 and 2 distractors
  fig3_letters_search_pose.png  search + pose per letter: search steps, pose steps, pose success
  fig4_planning_time.png        planning time per step against N_sim
  fig5_pose_error.png           refined pose error (mm, deg) per letter
  fig6_L_paper_planner.png      fig1 with the paper's planner (config/ape_paper.yaml)
  fig7_letters_paper_planner.png  every letter alone: our planner vs the paper's, same scenes
and tables.md (markdown tables of the same figures, paired comparisons of settings that
share scenes, the search's policies side by side (groups policies, policies_mid), and every setting against the same setting in another world, --against). Every success rate has its Wilson 95 % interval, every mean a seeded percentile
bootstrap 95 % interval (2000 resamples), in the tables ([lo, hi]) and as error bars; paired
comparisons give the difference of rates with Newcombe's paired interval and the exact McNemar
p-value, and the mean difference of steps with a paired bootstrap interval (scripts/intervals.py).
matplotlib (Agg), stdlib otherwise.
"""
import argparse
import csv
import glob
import math
import os
import re

import matplotlib
matplotlib.use("Agg")
import compare_policies  # noqa: E402  (scripts/compare_policies.py, next to this script)
import intervals as iv  # noqa: E402  (scripts/intervals.py, next to this script)
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LETTERS = ["I", "O", "L", "T", "U", "Z", "H"]
OBS_COLOUR = {"grid": "#1f77b4", "binary": "#d62728"}


def load(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def load_group(csvdir, group):
    rows = []
    for p in sorted(glob.glob(os.path.join(csvdir, group, "*.csv"))):
        part = load(p)
        # The CSV has no distractor column: take it from the setting's name (..._d<N>.csv).
        m = re.search(r"_d(\d+)(_[a-z]+)?\.csv$", p)
        for r in part:
            r.setdefault("distractors", m.group(1) if m else "0")
        rows += part
    return rows


def num(r, k):
    v = r.get(k, "")
    try:
        return float(v)
    except ValueError:
        return float("nan")


def mean(xs):
    xs = [x for x in xs if not math.isnan(x)]
    return sum(xs) / len(xs) if xs else float("nan")


def pct(xs, q):
    xs = sorted(x for x in xs if not math.isnan(x))
    if not xs:
        return float("nan")
    i = q * (len(xs) - 1)
    lo, hi = int(math.floor(i)), int(math.ceil(i))
    return xs[lo] + (xs[hi] - xs[lo]) * (i - lo)


def letters_of(rows):
    seen = {r["object"] for r in rows}
    return [l for l in LETTERS if l in seen] + sorted(seen - set(LETTERS))


def select(rows, **kw):
    return [r for r in rows if all(str(r.get(k)) == str(v) for k, v in kw.items())]


def rate_kn(k, n, prefix, into):
    """into[prefix], into[prefix_lo], into[prefix_hi]: the rate k / n and its Wilson 95 %."""
    into[prefix] = k / n if n else float("nan")
    into[prefix + "_lo"], into[prefix + "_hi"] = iv.wilson(k, n)
    return into


def rate(rows, key, prefix, into):
    """rate_kn of the rows whose key == 1."""
    return rate_kn(sum(1 for r in rows if num(r, key) == 1), len(rows), prefix, into)


def avg(xs, prefix, into):
    """into[prefix], into[prefix_lo], into[prefix_hi]: the mean and its bootstrap 95 %."""
    into[prefix] = mean(xs)
    into[prefix + "_lo"], into[prefix + "_hi"] = iv.boot_ci(xs)
    return into


def stats(rows):
    """n, success rate (Wilson 95 %), mean steps (all episodes; a failure counts its budget;
    bootstrap 95 %)."""
    st = [num(r, "steps") for r in rows]
    out = {"n": len(rows)}
    rate(rows, "success", "success", out)
    return avg(st, "steps", out)


def ci(st, key, f="%.2f"):
    """'value [lo, hi]' of st[key]."""
    return (f + " [" + f + ", " + f + "]") % (st[key], st[key + "_lo"], st[key + "_hi"])


def errs(sts, key):
    """Asymmetric error bars (matplotlib's yerr) from the intervals of a list of stats."""
    lo = [max(0.0, s[key] - s[key + "_lo"]) if s else float("nan") for s in sts]
    hi = [max(0.0, s[key + "_hi"] - s[key]) if s else float("nan") for s in sts]
    return [lo, hi]


# ------------------------------------------------------------------------------ figures

def fig_L(rows, out, tables, planner="our planner"):
    obs_list = [o for o in ("grid", "binary") if select(rows, observation=o)]
    nsims = sorted({int(r["n_sim"]) for r in rows})
    ks = sorted({int(r["particles"]) for r in rows})
    cmap = plt.get_cmap("viridis")
    colour = {n: cmap(i / max(1, len(nsims) - 1)) for i, n in enumerate(nsims)}
    size = {k: 30 + 200 * i / max(1, len(ks) - 1) for i, k in enumerate(ks)}
    fig, axes = plt.subplots(1, len(obs_list), figsize=(6.2 * len(obs_list), 5.2), sharex=True, sharey=True,
                             squeeze=False)
    lines = ["| obs | N_sim | K | episodes | success [95 % CI] | mean steps [95 % CI] |",
             "|---|---|---|---|---|---|"]
    for ax, o in zip(axes[0], obs_list):
        for n in nsims:
            for k in ks:
                s = stats(select(rows, observation=o, n_sim=n, particles=k))
                if not s["n"]:
                    continue
                ax.errorbar([s["steps"]], [s["success"]], xerr=errs([s], "steps"), yerr=errs([s], "success"),
                            fmt="none", ecolor=colour[n], alpha=0.35, linewidth=0.8, zorder=1)
                ax.scatter(s["steps"], s["success"], s=size[k], color=colour[n], alpha=0.8,
                           edgecolors="black", linewidths=0.5, zorder=2)
                lines.append("| %s | %d | %d | %d | %s | %s |" % (o, n, k, s["n"], ci(s, "success"),
                                                               ci(s, "steps", "%.1f")))
        ax.set_title("L, %s observation (search only, %s)\nbars: 95 %% intervals" % (o, planner))
        ax.set_xlabel("mean steps per episode")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("success rate")
    axes[0][0].set_ylim(-0.05, 1.08)
    h_n = [plt.Line2D([], [], marker="o", ls="", color=colour[n], markersize=8, label="N_sim %d" % n) for n in nsims]
    h_k = [plt.scatter([], [], s=size[k], color="white", edgecolors="black", label="K %d" % k) for k in ks]
    fig.legend(handles=h_n + h_k, loc="center right", frameon=False, labelspacing=1.2)
    fig.tight_layout(rect=(0, 0, 0.86, 1))
    fig.savefig(out, dpi=110)
    plt.close(fig)
    tables.append(("The L: every (N_sim, K), %s" % planner, lines))


def bars(ax, letters, series, key):
    """Grouped bars: series = [(label, colour, hatch, {letter: stats})], with the 95 % interval
    of key (key_lo, key_hi) as error bars."""
    w = 0.8 / len(series)
    for i, (label, col, hatch, per) in enumerate(series):
        xs = [j + (i - (len(series) - 1) / 2) * w for j in range(len(letters))]
        ys = [per.get(l, {}).get(key, float("nan")) for l in letters]
        es = errs([per.get(l) for l in letters], key)
        ax.bar(xs, ys, w, yerr=es, color=col, hatch=hatch, edgecolor="black", linewidth=0.5,
               label=label, capsize=2, alpha=0.9 if not hatch else 0.6)
    ax.set_xticks(range(len(letters)))
    ax.set_xticklabels(letters)
    ax.grid(axis="y", alpha=0.3)


def letter_series(rows, letters, label, colour, hatch):
    """One bar series of a per-letter figure: the stats of each letter and of all."""
    per = {l: stats(select(rows, object=l)) for l in letters}
    per["all"] = stats(rows)
    return (label, colour, hatch, per)


def letters_figure(series, letters, out, title, xlabel, table_title, tables):
    """Mean steps above success rates, one group of bars per letter, and their table."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 7.5), sharex=True)
    bars(a1, letters, series, "steps")
    a1.set_ylabel("mean steps (95 % CI)")
    a1.set_title(title)
    bars(a2, letters, series, "success")
    a2.set_ylabel("success rate (Wilson 95 %)")
    a2.set_ylim(0, 1.05)
    a2.set_xlabel(xlabel)
    a1.set_ylim(0, 112)
    a1.legend(ncol=4, fontsize=9, loc="upper center", bbox_to_anchor=(0.5, -0.02), frameon=False)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    head = "| letter | " + " | ".join("%s: success / steps [95 %% CI]" % x[0] for x in series) + " |"
    lines = [head, "|---" * (len(series) + 1) + "|"]
    for l in letters + ["all"]:
        lines.append("| %s | %s |" % (l, " | ".join(
            "%s / %s" % (ci(x[3][l], "success"), ci(x[3][l], "steps", "%.1f")) for x in series)))
    tables.append(("%s (n = %d episodes per cell)" % (table_title, series[0][3][letters[0]]["n"]),
                   lines))


def fig_letters(rows, out, tables):
    letters = letters_of(rows)
    series = []
    for d in sorted({int(r["distractors"]) for r in rows}):
        for o in ("grid", "binary"):
            sel = select(rows, observation=o, distractors=d)
            if sel:
                series.append(letter_series(sel, letters, "%s, %d distractors" % (o, d),
                                            OBS_COLOUR[o], "//" if d else ""))
    letters_figure(series, letters, out, "Search, every letter, N_sim = K = 200 (flat placement)",
                   "letter (number of cubes: I 3, O 4, L 4, T 5, U 5, Z 5, H 7)",
                   "Every letter, search only, N_sim = K = 200", tables)


def fig_planners(ours, paper, out, tables):
    """Every letter, alone on the table, N_sim = K = 200: our planner against the paper's, on the
    same scenes (groups letters, distractors 0, and letters_paper)."""
    letters = letters_of(ours + paper)
    series = []
    for o in ("grid", "binary"):
        for name, rows, hatch in (("our planner", ours, ""), ("paper's planner", paper, "//")):
            sel = select(rows, observation=o)
            if sel:
                series.append(letter_series(sel, letters, "%s, %s" % (o, name), OBS_COLOUR[o], hatch))
    letters_figure(series, letters, out,
                   "Search, every letter, N_sim = K = 200, no distractors: our planner vs the paper's",
                   "letter", "Every letter, our planner vs the paper's, N_sim = K = 200, no distractors",
                   tables)


def pose_stats(rows):
    st = stats(rows)
    ran = [r for r in rows if num(r, "pose_ran") == 1]
    st["pose_ran"] = len(ran) / len(rows) if rows else float("nan")
    rate(rows, "pose_success", "pose_success", st)
    st["pose_success_given_ran"] = mean([num(r, "pose_success") for r in ran]) if ran else float("nan")
    ps = [num(r, "pose_steps") for r in ran]
    avg(ps, "pose_steps", st)
    both = sum(1 for r in rows if num(r, "success") == 1 and num(r, "pose_success") == 1)
    rate_kn(both, len(rows), "both", st)
    return st


def fig_pose(rows, out, tables):
    letters = letters_of(rows)
    series = []
    for o in ("grid", "binary"):
        sel = select(rows, observation=o)
        if not sel:
            continue
        per = {l: pose_stats(select(sel, object=l)) for l in letters}
        per["all"] = pose_stats(sel)
        series.append(("%s search, hand-off" % o, OBS_COLOUR[o], "", per))
    fig, ax = plt.subplots(4, 1, figsize=(10, 10.5), sharex=True)
    bars(ax[0], letters, series, "steps")
    ax[0].set_ylabel("search steps")
    ax[0].set_title("Search + pose, every letter, any placement, N_sim = K = 200 (bars: 95 % intervals)")
    bars(ax[1], letters, series, "pose_steps")
    ax[1].set_ylabel("pose steps\n(episodes that ran it)")
    bars(ax[2], letters, series, "success")
    ax[2].set_ylabel("search success")
    ax[2].set_ylim(0, 1.05)
    bars(ax[3], letters, series, "pose_success")
    ax[3].set_ylabel("pose success\n(of all episodes)")
    ax[3].set_ylim(0, 1.05)
    ax[3].set_xlabel("letter")
    ax[0].set_ylim(0, 112)
    ax[0].legend(fontsize=9, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.02), frameon=False)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    lines = ["| obs | letter | n | search success [95 % CI] | search steps [95 % CI] | pose ran | "
             "pose steps [95 % CI] | pose success [95 % CI] | pose success given ran | "
             "search and pose success [95 % CI] |", "|---" * 10 + "|"]
    for s in series:
        for l in letters + ["all"]:
            st = s[3][l]
            lines.append("| %s | %s | %d | %s | %s | %.2f | %s | %s | %.2f | %s |" % (
                s[0].split()[0], l, st["n"], ci(st, "success"), ci(st, "steps", "%.1f"),
                st["pose_ran"], ci(st, "pose_steps", "%.1f"), ci(st, "pose_success"),
                st["pose_success_given_ran"], ci(st, "both")))
    tables.append(("Search + pose, any placement, N_sim = K = 200", lines))
    return series, letters


def fig_pose_error(rows, out, tables):
    letters = letters_of(rows)
    obs_list = [o for o in ("grid", "binary") if select(rows, observation=o)]
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    w = 0.8 / len(obs_list)
    lines = ["| obs | letter | refined | mm median [95 % CI] | mm p95 | deg median [95 % CI] | deg p95 |",
             "|---" * 7 + "|"]
    for i, o in enumerate(obs_list):
        for ax, key in zip(axes, ("pose_error_mm", "pose_error_deg")):
            data, pos = [], []
            for j, l in enumerate(letters):
                v = [num(r, key) for r in select(rows, observation=o, object=l) if num(r, "pose_ran") == 1]
                v = [x for x in v if not math.isnan(x)]
                data.append(v if v else [float("nan")])
                pos.append(j + (i - (len(obs_list) - 1) / 2) * w)
            bp = ax.boxplot(data, positions=pos, widths=w * 0.85, patch_artist=True, manage_ticks=False,
                            showfliers=True, flierprops={"markersize": 3})
            for b in bp["boxes"]:
                b.set_facecolor(OBS_COLOUR[o])
                b.set_alpha(0.6)
        for l in letters + ["all"]:
            sel = select(rows, observation=o) if l == "all" else select(rows, observation=o, object=l)
            ran = [r for r in sel if num(r, "pose_ran") == 1]
            mm = [num(r, "pose_error_mm") for r in ran]
            dg = [num(r, "pose_error_deg") for r in ran]
            med = lambda xs: pct(xs, .5)  # noqa: E731
            lines.append("| %s | %s | %d | %.2f [%.2f, %.2f] | %.2f | %.2f [%.2f, %.2f] | %.2f |" % (
                o, l, len(ran), pct(mm, .5), *iv.boot_ci(mm, stat=med), pct(mm, .95),
                pct(dg, .5), *iv.boot_ci(dg, stat=med), pct(dg, .95)))
    axes[0].set_ylabel("position error (mm)")
    axes[1].set_ylabel("orientation error (deg)")
    axes[0].set_title("Refined pose error per letter (Bullet, search + pose, episodes whose pose phase ran)")
    counts = {l: [len([r for r in select(rows, observation=o, object=l) if num(r, "pose_ran") == 1])
                  for o in obs_list] for l in letters}
    axes[1].set_xticks(range(len(letters)))
    axes[1].set_xticklabels(["%s\nn=%s" % (l, "/".join(str(c) for c in counts[l])) for l in letters])
    axes[1].set_xlabel("letter (n = refined episodes, %s)" % " / ".join(obs_list))
    for ax in axes:
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(handles=[plt.Rectangle((0, 0), 1, 1, color=OBS_COLOUR[o], alpha=0.6, label="%s search" % o)
                            for o in obs_list], fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    tables.append(("Refined pose error (Bullet, search + pose)", lines))


def fig_planning(rows, out, tables):
    obs_list = [o for o in ("grid", "binary") if select(rows, observation=o)]
    nsims = sorted({int(r["n_sim"]) for r in rows})
    ks = sorted({int(r["particles"]) for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
    lines = ["| obs | N_sim | episodes | median of per-episode mean ms [95 % CI] | mean of per-episode "
             "mean ms [95 % CI] | p95 of per-episode mean ms | median of per-episode p95 ms |", "|---" * 7 + "|"]
    for o in obs_list:
        med, med_st, p95, p95p95 = [], [], [], []
        for n in nsims:
            sel = select(rows, observation=o, n_sim=n)
            m = [num(r, "mean_planning_ms") for r in sel]
            p = [num(r, "p95_planning_ms") for r in sel]
            med.append(pct(m, .5))
            lo, hi = iv.boot_ci(m, stat=lambda xs: pct(xs, .5))
            med_st.append({"m": med[-1], "m_lo": lo, "m_hi": hi})
            mn = avg(m, "ms", {})
            p95.append(pct(m, .95))
            p95p95.append(pct(p, .5))
            lines.append("| %s | %d | %d | %s | %s | %.3f | %.3f |" % (
                o, n, len(sel), ci(med_st[-1], "m", "%.3f"), ci(mn, "ms", "%.3f"), p95[-1], p95p95[-1]))
        axes[0].errorbar(nsims, med, yerr=errs(med_st, "m"), fmt="o-", color=OBS_COLOUR[o], capsize=2,
                         label="%s: median of per-episode mean (95 %% CI)" % o)
        axes[0].plot(nsims, p95, "s--", color=OBS_COLOUR[o], label="%s: p95 of per-episode mean" % o)
        axes[0].plot(nsims, p95p95, "^:", color=OBS_COLOUR[o], label="%s: median of per-episode p95" % o)
    axes[0].set_title("Planning time per step, L, all K pooled")
    cmap = plt.get_cmap("plasma")
    for i, k in enumerate(ks):
        for o, ls in zip(obs_list, ("-", "--")):
            med = [pct([num(r, "mean_planning_ms") for r in select(rows, observation=o, n_sim=n, particles=k)], .5)
                   for n in nsims]
            axes[1].plot(nsims, med, ls, marker="o", markersize=4, color=cmap(i / max(1, len(ks) - 0.5)),
                         label="K %d, %s" % (k, o))
    axes[1].set_title("Median of per-episode mean planning ms, per K")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(nsims)
        ax.set_xticklabels([str(n) for n in nsims])
        ax.set_xlabel("N_sim (simulations per step)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7.5, ncol=2 if ax is axes[1] else 1)
    axes[0].set_ylabel("planning time per step (ms)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    tables.append(("Planning time per step (search, the L)", lines))


# ------------------------------------------------------------------ paired comparisons

# The fields that make an episode's scene. Every setting of a group has the same seed, so the
# episode with the same object and index has the same scene in every setting of the group (and
# in another group with the same seed, objects, placement and episodes: L_nsim_k and
# L_nsim_k_paper). pair_up checks these fields rather than trusting that.
SCENE = ("object", "seed", "placement", "orientation", "anchor_x", "anchor_y")


def pair_up(rows_a, rows_b, match=()):
    """[(a, b)]: the rows of a and b with the same object, episode and match fields; None if a
    pair's scene fields differ (the two do not share scenes)."""
    def key(r):
        return tuple(r[k] for k in ("object", "episode") + tuple(match))
    idx = {key(r): r for r in rows_b}
    pairs = []
    for r in rows_a:
        q = idx.get(key(r))
        if q is None:
            continue
        if any(r[k] != q[k] for k in SCENE):
            return None
        pairs.append((r, q))
    return pairs


PAIRED_HEAD = ["| comparison (A vs B) | pairs | scenes | rate of | A | B | A − B [95 % CI] | only A / only B "
               "| McNemar p | mean of | A | B | A − B [95 % CI] |", "|---" * 13 + "|"]


def paired_counts(pairs, succ):
    """(both, only A, only B, neither) of the pairs' successes in the column succ."""
    ok = lambda r: num(r, succ) == 1  # noqa: E731
    a = sum(1 for x, y in pairs if ok(x) and ok(y))
    b = sum(1 for x, y in pairs if ok(x) and not ok(y))
    c = sum(1 for x, y in pairs if not ok(x) and ok(y))
    return a, b, c, len(pairs) - a - b - c


def paired_line(label, pairs, succ="success", meas="steps", only_ran=False):
    """One row of the paired table: the rates of succ (Newcombe's paired interval, exact
    McNemar) and the means of meas (paired bootstrap, resampling whole scenes)."""
    if not pairs:
        return None
    a, b, c, d = paired_counts(pairs, succ)
    th, lo, hi = iv.newcombe_paired(a, b, c, d)
    p = iv.mcnemar_exact(b, c)
    head = "| %s | %d | %d | %s | %.2f | %.2f | %+.2f [%+.2f, %+.2f] | %d / %d | %s |" % (
        label, len(pairs), len({(x["object"], x["seed"]) for x, _ in pairs}), succ, (a + b) / len(pairs),
        (a + c) / len(pairs), th, lo, hi, b, c,
        ("%.2g" % p) if p >= 1e-4 else ("%.1e" % p) if p > 0 else "< 1e-300")
    if meas is None:
        return head + " – | | | |"
    mp = [(x, y) for x, y in pairs if not only_ran or (num(x, "pose_ran") == 1 and num(y, "pose_ran") == 1)]
    vals = [(num(x, meas), num(y, meas)) for x, y in mp]
    scenes = [(x["object"], x["seed"]) for x, _ in mp]
    md, mlo, mhi = iv.paired_boot_diff(vals, clusters=scenes)
    ma, mb = mean([v for v, _ in vals]), mean([v for _, v in vals])
    f = "%.3f" if meas.endswith("_ms") else "%.1f"
    meas_name = meas + (" (both ran)" if only_ran else "")
    g = "%+" + f[1:]
    return head + (" %s (%d pairs) | " + f + " | " + f + " | " + g + " [" + g + ", " + g + "] |") % (
        meas_name, len(mp), ma, mb, md, mlo, mhi)


def paired_tables(L, L_paper, letters, letters_paper, pose, prior, tables):
    lines = list(PAIRED_HEAD)
    notes = []

    def add(label, A, B, match=(), **kw):
        pairs = pair_up(A, B, match)
        if pairs is None:
            notes.append("%s: not compared, the two do not share scenes" % label)
            return
        line = paired_line(label, pairs, **kw)
        if line:
            lines.append(line)

    def obs_pair(rows):
        return select(rows, observation="grid"), select(rows, observation="binary")

    if letters:
        for d in sorted({int(r["distractors"]) for r in letters}):
            g, b = obs_pair(select(letters, distractors=d))
            add("letters, %d distractors: grid vs binary observation" % d, g, b)
            if d == 0:
                for l in letters_of(letters):
                    add("&nbsp;&nbsp;letter %s" % l, select(g, object=l), select(b, object=l))
        ds = sorted({int(r["distractors"]) for r in letters})
        if len(ds) > 1:
            for o in ("grid", "binary"):
                add("letters, %s: %d vs %d distractors" % (o, ds[0], ds[-1]),
                    select(letters, observation=o, distractors=ds[0]),
                    select(letters, observation=o, distractors=ds[-1]))
    if pose:
        g, b = obs_pair(pose)
        add("letters, search + pose: grid vs binary observation (search)", g, b)
        add("letters, search + pose: grid vs binary observation (pose)", g, b, succ="pose_success",
            meas="pose_steps", only_ran=True)
        # The same episodes, the pose phase's outcome against the search's: what the 3D phase
        # started from the hand-off adds (or loses).
        for l in [None] + letters_of(g):
            sel = g if l is None else select(g, object=l)
            as_pose = [dict(r, success=r["pose_success"]) for r in sel]
            if l is not None and all(r["success"] == q["success"] for r, q in zip(as_pose, sel)):
                continue  # the letters where the two never differ: in the row of all letters
            add("letters, search + pose, grid%s: pose vs search success (same episodes)" %
                ("" if l is None else ", letter " + l), as_pose, sel, meas=None)
    for name, rows in (("our planner", L), ("the paper's planner", L_paper)):
        if not rows:
            continue
        g, b = obs_pair(rows)
        add("L, %s, every (N_sim, K): grid vs binary" % name, g, b, ("n_sim", "particles"))
        nsims = sorted({int(r["n_sim"]) for r in rows})
        ks = sorted({int(r["particles"]) for r in rows})
        for o in ("grid", "binary"):
            sel = select(rows, observation=o)
            if not sel:
                continue
            add("L, %s, %s: N_sim %d vs %d (every K)" % (name, o, nsims[-1], nsims[0]),
                select(sel, n_sim=nsims[-1]), select(sel, n_sim=nsims[0]), ("particles",))
            add("L, %s, %s: K %d vs %d (every N_sim)" % (name, o, ks[-1], ks[0]),
                select(sel, particles=ks[-1]), select(sel, particles=ks[0]), ("n_sim",))
    if L and L_paper:
        ks = {r["particles"] for r in L_paper}
        for o in ("grid", "binary"):
            ours = [r for r in select(L, observation=o) if r["particles"] in ks]
            add("L, %s, the paper's (N_sim, K): our planner vs the paper's" % o, ours,
                select(L_paper, observation=o), ("n_sim", "particles"))
    if letters and letters_paper:
        for o in ("grid", "binary"):
            ours = select(letters, observation=o, distractors=0)
            theirs = select(letters_paper, observation=o)
            add("letters, %s, no distractors: our planner vs the paper's" % o, ours, theirs)
            for l in letters_of(ours):
                add("&nbsp;&nbsp;letter %s" % l, select(ours, object=l), select(theirs, object=l))
    if prior and pose:
        # The uniform prior's group against the hand-off setting of letters_pose (same scenes).
        h = select(pose, observation=prior[0]["observation"], pose_prior="handoff")
        u = select(prior, pose_prior="uniform")
        if h and u:
            w = "%s world, search + pose, %s observation" % (prior[0]["world"], prior[0]["observation"])
            add("%s: hand-off vs uniform pose prior" % w, h, u, succ="pose_success", meas="pose_steps",
                only_ran=True)
            add("%s: hand-off vs uniform pose prior" % w, h, u, succ="pose_success",
                meas="pose_mean_planning_ms", only_ran=True)
    if len(lines) > len(PAIRED_HEAD):
        lines += ["", "A and B ran on the same scenes (same object, episode index and scene fields "
                  "%s). Rates: the difference with Newcombe's paired 95 %% interval (method 10), the "
                  "discordant pairs and the exact two-sided McNemar p. Means: the paired difference with "
                  "a percentile bootstrap 95 %% interval (%d resamples, seed %d) that resamples whole "
                  "scenes, so pooled comparisons (the L's settings repeat its %s scenes) are not "
                  "over-confident; McNemar's p treats each pair as independent and is optimistic for "
                  "those pooled rows." % (", ".join(SCENE[1:]), iv.B, iv.SEED,
                                          len({r["seed"] for r in L}) if L else "few")]
        lines += notes
        tables.append(("Paired comparisons (settings that share scenes)", lines))


def policies_table(rows, where, tables):
    """The search's policies side by side (scripts/compare_policies.py's table), the planner
    first; the rows of one group, one setting per policy, the same scenes."""
    by_policy = {}
    for r in rows:
        by_policy.setdefault(r.get("policy") or "pomcp", {})[(r["episode"], r["object"],
                                                               r["seed"])] = r
    known = ["pomcp", "sweep", "greedy", "oracle"]  # the planner first, the yardstick last
    order = sorted(by_policy, key=lambda p: (known.index(p) if p in known else len(known), p))
    if len(order) < 2:
        return
    lines = compare_policies.table([(p, by_policy[p]) for p in order], per_object=True)
    tables.append(("The search's policies side by side, %s" % where, lines))


def world_table(csv_dir, other_dir, tables):
    """Every setting of the sweep in this world (the Bullet world) against the same setting in
    another (the grid world), on the same scenes: the rates in both, their paired difference,
    and the share of episodes with the same outcome."""
    lines = ["| group | setting | pairs | success here | success there | here − there [95 % CI] | "
             "same outcome | pose success here | pose success there | mean steps here / there |",
             "|---" * 10 + "|"]
    total = [0, 0]
    for path in sorted(glob.glob(os.path.join(csv_dir, "*", "*.csv"))):
        if ".part" in path:
            continue
        rel = os.path.relpath(path, csv_dir)
        there = os.path.join(other_dir, rel)
        if not os.path.exists(there):
            continue
        pairs = pair_up(load(path), load(there))
        if not pairs:
            continue
        ok = lambda r, k="success": num(r, k) == 1  # noqa: E731
        a, b, c, d = paired_counts(pairs, "success")
        th, lo, hi = iv.newcombe_paired(a, b, c, d)
        same = sum(1 for x, y in pairs if ok(x) == ok(y) and
                   ok(x, "pose_success") == ok(y, "pose_success"))
        total[0] += same
        total[1] += len(pairs)
        pose = pairs[0][0]["phase"] == "search+pose"
        lines.append("| %s | %s | %d | %.3f | %.3f | %+.3f [%+.3f, %+.3f] | %d (%.3f) | %s | %s | %.1f / %.1f |" % (
            os.path.dirname(rel), os.path.basename(rel)[:-4], len(pairs), (a + b) / len(pairs),
            (a + c) / len(pairs), th, lo, hi, same, same / len(pairs),
            "%.3f" % mean([num(x, "pose_success") for x, _ in pairs]) if pose else "–",
            "%.3f" % mean([num(y, "pose_success") for _, y in pairs]) if pose else "–",
            mean([num(x, "steps") for x, _ in pairs]), mean([num(y, "steps") for _, y in pairs])))
    if total[1]:
        lines += ["", "Same outcome: the search's success and the pose phase's success agree in both "
                  "worlds; in all: %d of %d episodes (%.3f)." % (total[0], total[1], total[0] / total[1])]
        tables.append(("This world (%s) against %s, every setting, the same scenes" % (
            os.path.relpath(csv_dir, ROOT), os.path.relpath(other_dir, ROOT)), lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csv", default=os.path.join(ROOT, "doc/results/csv"), help="sweep output dir")
    ap.add_argument("--out", default=os.path.join(ROOT, "doc/results"), help="where the PNGs go")
    ap.add_argument("--prefix", default="", help="prefix of the PNG names")
    ap.add_argument("--against", default=os.path.join(ROOT, "doc/results/csv_grid"),
                    help="another world's sweep of the same settings (default: the grid world's); "
                         "its rows are paired with these, setting by setting ('' for none)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    plt.rcParams.update({"font.size": 10})
    tables, made = [], []

    def path(name):
        made.append(os.path.join(a.out, a.prefix + name))
        return made[-1]

    L = load_group(a.csv, "L_nsim_k")
    if L:
        fig_L(L, path("fig1_L_steps_vs_success.png"), tables)
        fig_planning(L, path("fig4_planning_time.png"), tables)
    L_paper = load_group(a.csv, "L_nsim_k_paper")
    if L_paper:
        fig_L(L_paper, path("fig6_L_paper_planner.png"), tables, "the paper's planner")
    letters = load_group(a.csv, "letters")
    if letters:
        fig_letters(letters, path("fig2_letters_search.png"), tables)
    pose = load_group(a.csv, "letters_pose")
    if pose:
        fig_pose(pose, path("fig3_letters_search_pose.png"), tables)
        if any(not math.isnan(num(r, "pose_error_mm")) for r in pose):
            fig_pose_error(pose, path("fig5_pose_error.png"), tables)
    letters_paper = load_group(a.csv, "letters_paper")
    if letters and letters_paper:
        fig_planners(select(letters, distractors=0), letters_paper,
                     path("fig7_letters_paper_planner.png"), tables)
    prior = load_group(a.csv, "letters_pose_prior")
    paired_tables(L, L_paper, letters, letters_paper, pose, prior, tables)
    policies = load_group(a.csv, "policies")
    policies_table(policies, "start in the corner", tables)
    policies_mid = load_group(a.csv, "policies_mid")
    policies_table(policies_mid, "start in the middle (10, 10)", tables)
    if a.against and os.path.isdir(a.against) and os.path.abspath(a.against) != os.path.abspath(a.csv):
        world_table(a.csv, a.against, tables)
    errors = [r for r in L + L_paper + letters + letters_paper + pose + prior + policies +
              policies_mid if r.get("error")]
    with open(os.path.join(a.out, a.prefix + "tables.md"), "w") as f:
        f.write("<!-- written by scripts/plot_results.py from %s -->\n" % os.path.relpath(a.csv, a.out))
        for title, lines in tables:
            f.write("\n### %s\n\n%s\n" % (title, "\n".join(lines)))
        f.write("\nEpisodes with an error message: %d\n" % len(errors))
    for m in made:
        print("wrote", m)
    print("wrote", os.path.join(a.out, a.prefix + "tables.md"))


if __name__ == "__main__":
    main()
