#!/usr/bin/env python3
"""compare_policies.py: the search's policies side by side, from ape_experiment's CSV rows.

  compare_policies.py REFERENCE.csv OTHER.csv [OTHER.csv ...] [--per-object]

Each CSV is one run of `ape_experiment --policy P` (its `policy` column names it); runs with
the same --seed, episodes and objects draw the same scenes, so their rows pair by (episode,
object, seed). Prints a Markdown table: per policy, the episodes, the search's success rate
with its 95 % Wilson interval, the mean moves of its successful episodes with a bootstrap
interval, and against the first CSV (the reference) the paired differences: success
(Newcombe, with the exact McNemar p), moves over the episodes both ended successfully, and
moves over every episode (a failed one at the moves it made, usually its budget).
--per-object adds one row per object and policy: success and mean moves.

stdlib only (and scripts/intervals.py); the intervals' resampling is seeded.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import intervals as iv  # noqa: E402  (scripts/intervals.py)


def read_run(path):
    """(policy name, {(episode, object, seed): row}) of one CSV; ValueError for a CSV without
    the columns this needs or with two policies in it."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"episode", "object", "seed", "steps", "success"}
    if not rows or not need <= set(rows[0]):
        raise ValueError(f"{path}: no rows with the columns {', '.join(sorted(need))}")
    # Rows written before the tool had a policy column: the file's name stands for it.
    stem = os.path.splitext(os.path.basename(path))[0]
    policies = {r.get("policy") or stem for r in rows}
    if len(policies) != 1:
        raise ValueError(f"{path}: rows of several policies ({', '.join(sorted(policies))})")
    return policies.pop(), {(r["episode"], r["object"], r["seed"]): r for r in rows}


def ok(row):
    return row["success"] in ("1", "true")


def summary(rows):
    """(episodes, successes, mean moves of the successes, (lo, hi) of that mean)."""
    moves = [float(r["steps"]) for r in rows if ok(r)]
    mean = sum(moves) / len(moves) if moves else float("nan")
    return len(rows), len(moves), mean, iv.boot_ci(moves)


def paired(ref, other):
    """Against the reference over the shared episodes: (n, success diff (d, lo, hi), McNemar p,
    moves diff (d, lo, hi) over the episodes both succeeded, their number, moves diff over
    every shared episode)."""
    keys = sorted(set(ref) & set(other))
    a = b = c = d = 0
    pairs = []
    # Every episode, a failure at the moves it made (its budget, or fewer if it ended
    # otherwise): the comparison the successes alone would bias towards the easy scenes.
    every = [(float(other[k]["steps"]), float(ref[k]["steps"])) for k in keys]
    for k in keys:
        x, y = ok(other[k]), ok(ref[k])
        a += x and y
        b += x and not y
        c += y and not x
        d += not x and not y
        if x and y:
            pairs.append((float(other[k]["steps"]), float(ref[k]["steps"])))
    return len(keys), iv.newcombe_paired(a, b, c, d), iv.mcnemar_exact(b, c), \
        iv.paired_boot_diff(pairs), len(pairs), iv.paired_boot_diff(every)


def fmt_ci(lo, hi, signed=False, digits=2):
    f = "{:" + ("+" if signed else "") + f".{digits}f}}"
    return f"[{f.format(lo)}, {f.format(hi)}]"


def table(runs, per_object=False):
    """The Markdown lines for runs [(policy, rows)], the first the reference."""
    ref_name, ref = runs[0]
    out = [f"| policy | episodes | success | moves (successes) | success vs {ref_name} "
           f"| moves vs {ref_name} (both succeeded) | moves vs {ref_name} (every episode) |",
           "|---|---|---|---|---|---|---|"]
    for name, rows in runs:
        n, k, mean, (lo, hi) = summary(list(rows.values()))
        wl, wh = iv.wilson(k, n)
        line = f"| {name} | {n} | {k / n:.3f} {fmt_ci(wl, wh)} | {mean:.1f} {fmt_ci(lo, hi, digits=1)} |"
        if rows is ref:
            line += " — | — | — |"
        else:
            m, (sd, sl, sh), p, (md, ml, mh), both, (ad, al, ah) = paired(ref, rows)
            line += (f" {sd:+.3f} {fmt_ci(sl, sh, True)} of {m}, p = {p:.2g} | "
                     f"{md:+.1f} {fmt_ci(ml, mh, True, 1)} over {both} | "
                     f"{ad:+.1f} {fmt_ci(al, ah, True, 1)} |")
        out.append(line)
    if per_object:
        objects = sorted({k[1] for _, rows in runs for k in rows})
        out += ["", "| object | " + " | ".join(name for name, _ in runs) + " |",
                "|---|" + "---|" * len(runs)]
        for o in objects:
            cells = []
            for _, rows in runs:
                n, k, mean, _ = summary([r for key, r in rows.items() if key[1] == o])
                cells.append(f"{k}/{n}, {mean:.1f} moves" if n else "—")
            out.append(f"| {o} | " + " | ".join(cells) + " |")
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv", nargs="+", help="the reference run first, then the others")
    ap.add_argument("--per-object", action="store_true", help="add a row per object")
    a = ap.parse_args(argv)
    if len(a.csv) < 2:
        ap.error("give the reference run and at least one other")
    try:
        runs = [read_run(p) for p in a.csv]
    except (OSError, ValueError) as e:
        print(f"compare_policies.py: {e}", file=sys.stderr)
        return 2
    print("\n".join(table(runs, a.per_object)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
