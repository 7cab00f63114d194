#!/usr/bin/python3
"""Run the study's sweep (config/sweep.yaml) with ape_experiment, in parallel processes.

Each setting of the sweep writes one CSV, <out>/<group>/<setting>.csv, and its JSON
summary next to it (<setting>.json, one object per shard). The sweep's own record
(settings, wall time, command) goes to <out>/sweep.json.

  scripts/sweep.py                       # the default sweep, Bullet world, doc/results/csv
  scripts/sweep.py --world grid          # the same sweep in the grid world (fast)
  scripts/sweep.py --quick               # a tiny smoke sweep (few settings, 1-2 episodes)
  scripts/sweep.py --jobs 4 --only letters --out /tmp/sweep

Copy the binaries first so that a rebuild does not change them under a long run:
  mkdir -p /tmp/sweepbin && cp -r "$(scripts/ws)/devel/lib" /tmp/sweepbin/
  scripts/sweep.py --bin /tmp/sweepbin/lib/active_pose_estimation/ape_experiment

stdlib only; reads YAML with python3-yaml if present, else a JSON file (--config x.json).
"""
import argparse
import concurrent.futures as cf
import itertools
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def default_bin():
    """ape_experiment of the clone's build workspace (scripts/ws names it)."""
    ws = os.environ.get("APE_WS") or subprocess.run(
        ["bash", os.path.join(ROOT, "scripts/ws")], capture_output=True, text=True).stdout.strip()
    return os.path.join(ws, "devel/lib/active_pose_estimation/ape_experiment")
LIST_KEYS = ("observation", "distractors", "n_sim", "particles")
KNOWN = {"objects", "phase", "observation", "placement", "distractors", "n_sim",
         "particles", "episodes", "seed", "shards", "search_config"}


def load_config(path):
    with open(path) as f:
        text = f.read()
    if path.endswith(".json"):
        return json.loads(text)
    try:
        import yaml
    except ImportError:
        sys.exit("sweep.py: python3-yaml is not installed; pass the sweep as JSON (--config x.json)")
    return yaml.safe_load(text)


def as_list(v):
    return list(v) if isinstance(v, (list, tuple)) else [v]


def expand(cfg, only=None):
    """The settings of the sweep: a list of dicts, one per CSV."""
    defaults = cfg.get("defaults", {}) or {}
    settings = []
    for g in cfg["groups"]:
        name = g["name"]
        if only and name not in only:
            continue
        bad = set(g) - KNOWN - {"name"}
        if bad:
            sys.exit("sweep.py: group %s: unknown key(s) %s" % (name, sorted(bad)))
        p = dict(defaults)
        p.update({k: v for k, v in g.items() if k != "name"})
        lists = [as_list(p[k]) for k in LIST_KEYS]
        for obs, dis, n, k in itertools.product(*lists):
            s = dict(p, observation=obs, distractors=int(dis), n_sim=int(n), particles=int(k),
                     group=name)
            s["objects"] = as_list(p.get("objects") or [])
            s["name"] = "%s_%s_n%d_k%d_d%d" % (
                s["phase"].replace("+", "_"), obs, s["n_sim"], s["particles"], s["distractors"])
            settings.append(s)
    return settings


def quick(settings):
    """A tiny smoke sweep: a few settings per group, 1-2 episodes each."""
    out, seen = [], {}
    for s in settings:
        g = s["group"]
        seen[g] = seen.get(g, 0) + 1
        if seen[g] > 2:
            continue
        s = dict(s, episodes=min(int(s["episodes"]), 2 if s["objects"] else 1), shards=1)
        out.append(s)
    return out


def command(a, s, shard, nshards, csv):
    search_config = a.search_config
    if s.get("search_config"):  # a group's own planner settings, relative to the repository
        search_config = os.path.join(ROOT, s["search_config"])
    cmd = [a.bin, "--config", search_config, "--objects", a.objects, "--urdf", a.urdf,
           "--world", a.world, "--phase", s["phase"],
           "--observation", s["observation"], "--placement", str(s["placement"]),
           "--distractors", str(s["distractors"]), "--n-sim", str(s["n_sim"]),
           "--particles", str(s["particles"]), "--episodes", str(s["episodes"]),
           "--seed", str(s["seed"]), "--shard", "%d/%d" % (shard, nshards), "--csv", csv]
    for o in s["objects"]:
        cmd += ["--object", str(o)]
    return cmd


def run_unit(a, s, shard, nshards, csv):
    t0 = time.time()
    cmd = command(a, s, shard, nshards, csv)
    env = dict(os.environ)
    # The libraries next to the binary (<lib>/active_pose_estimation/ape_experiment), so a
    # copied binary uses its copied libraries and not those of a rebuilt workspace.
    lib = os.path.dirname(os.path.dirname(os.path.abspath(a.bin)))
    env["LD_LIBRARY_PATH"] = lib + (":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, env=env)
    summary = None
    lines = [l for l in p.stdout.splitlines() if l.strip()]
    if lines:
        try:
            summary = json.loads(lines[-1])
        except ValueError:
            pass
    return {"rc": p.returncode, "summary": summary, "wall_s": time.time() - t0,
            "stderr": p.stderr[-2000:] if p.returncode else "", "cmd": cmd}


def merge_csv(parts, dest):
    header, rows = None, []
    for part in parts:
        with open(part) as f:
            lines = f.read().splitlines()
        if not lines:
            continue
        if header is None:
            header = lines[0]
        rows += lines[1:]
    with open(dest, "w") as f:
        f.write((header or "") + "\n")
        for r in rows:
            f.write(r + "\n")
    for part in parts:
        os.remove(part)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default=os.path.join(ROOT, "config/sweep.yaml"), help="the sweep")
    ap.add_argument("--world", default="bullet", choices=["grid", "bullet"])
    ap.add_argument("--quick", action="store_true", help="a tiny smoke sweep")
    ap.add_argument("--only", action="append", help="run only this group (repeatable)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel processes")
    ap.add_argument("--out", help="output dir (default doc/results/csv for bullet, "
                    "doc/results/csv_grid for grid, /tmp/ape_sweep_quick for --quick)")
    ap.add_argument("--bin", help="ape_experiment (default: the build workspace's)")
    ap.add_argument("--search-config", default=os.path.join(ROOT, "config/ape.yaml"),
                    help="the configuration (search, pose, perception) of every group that "
                         "names none")
    ap.add_argument("--objects", default=os.path.join(ROOT, "config/objects.yaml"))
    ap.add_argument("--urdf", default=os.path.join(ROOT, "urdf/panda.urdf"))
    ap.add_argument("--dry-run", action="store_true", help="print the commands only")
    a = ap.parse_args()
    a.bin = a.bin or default_bin()

    settings = expand(load_config(a.config), a.only)
    if a.quick:
        settings = quick(settings)
    if not a.out:
        a.out = ("/tmp/ape_sweep_quick" if a.quick else
                 os.path.join(ROOT, "doc/results", "csv" if a.world == "bullet" else "csv_grid"))
    if not os.path.exists(a.bin):
        sys.exit("sweep.py: no ape_experiment at %s (build, or pass --bin)" % a.bin)

    units = []
    for s in settings:
        d = os.path.join(a.out, s["group"])
        os.makedirs(d, exist_ok=True)
        n = max(1, int(s.get("shards", 1)))
        for i in range(n):
            units.append((s, i, n, os.path.join(d, "%s.part%d.csv" % (s["name"], i))))
    if a.dry_run:
        for s, i, n, csv in units:
            print(" ".join(command(a, s, i, n, csv)))
        return
    # Longest first (pose and large N_sim * K), so that the pool ends together.
    def cost(u):
        s = u[0]
        nobj = len(s["objects"]) or 7
        return (5 if "pose" in s["phase"] else 1) * nobj * s["episodes"] * (1 + s["n_sim"] * s["particles"] / 4e4) / u[2]
    units.sort(key=cost, reverse=True)

    print("sweep: %d settings, %d runs, world %s, %d jobs, out %s" %
          (len(settings), len(units), a.world, a.jobs, a.out), flush=True)
    t0 = time.time()
    results, failed = {}, 0
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futs = {pool.submit(run_unit, a, s, i, n, csv): (s, i, n, csv) for s, i, n, csv in units}
        for done, fut in enumerate(cf.as_completed(futs), 1):
            s, i, n, csv = futs[fut]
            r = fut.result()
            results.setdefault(s["name"] + "|" + s["group"], []).append((i, csv, r))
            sm = r["summary"] or {}
            status = "ok" if r["rc"] == 0 else "FAILED rc=%d" % r["rc"]
            if r["rc"]:
                failed += 1
            print("[%3d/%d %6.1fs] %-10s %-40s shard %d/%d %5.1fs  %s  success %s  steps %s" % (
                done, len(units), time.time() - t0, s["group"], s["name"], i, n, r["wall_s"], status,
                sm.get("success_rate"), sm.get("mean_steps")), flush=True)
            if r["rc"]:
                print(r["stderr"], file=sys.stderr)
    wall = time.time() - t0

    record = {"world": a.world, "jobs": a.jobs, "wall_s": wall, "quick": a.quick,
              "config": os.path.relpath(a.config, ROOT) if a.config.startswith(ROOT) else a.config,
              "bin": a.bin, "started": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(t0)),
              "settings": []}
    for s in settings:
        key = s["name"] + "|" + s["group"]
        parts = sorted(results.get(key, []), key=lambda x: x[0])
        d = os.path.join(a.out, s["group"])
        merge_csv([c for _, c, r in parts if os.path.exists(c)], os.path.join(d, s["name"] + ".csv"))
        with open(os.path.join(d, s["name"] + ".json"), "w") as f:
            json.dump([r["summary"] for _, _, r in parts], f)
        record["settings"].append(dict(s, csv=os.path.join(s["group"], s["name"] + ".csv"),
                                       wall_s=sum(r["wall_s"] for _, _, r in parts),
                                       ok=all(r["rc"] == 0 for _, _, r in parts)))
    with open(os.path.join(a.out, "sweep.json"), "w") as f:
        json.dump(record, f, indent=1)
    print("sweep: done, %d settings, %d failed runs, total wall time %.1f s (%.1f min), %d jobs" %
          (len(settings), failed, wall, wall / 60, a.jobs))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
