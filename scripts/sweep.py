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

On several machines: --scheduler ADDRESS hands every shard to a Dask distributed scheduler
(python3-distributed; imported only then). A worker runs the shard's ape_experiment and sends
its CSV rows and JSON summary back; this process writes every file, so the workers share no
file system -- but the binary (--bin), its libraries next to it, the configs (--config,
--search-config, --objects, --urdf, a group's search_config) must exist at the same paths on
every worker. --scheduler local:N starts a LocalCluster of N one-thread worker processes on
this machine (for tests). The results are the same as with the local runner, row for row,
apart from the timing columns (mean_planning_ms, p95_planning_ms, pose_mean_planning_ms,
wall_s): every shard is a deterministic function of its seed and options.
  dask-scheduler --port 8786 &                    # on one host
  dask-worker tcp://HOST:8786 --nworkers 2 --nthreads 1   # on every host
  scripts/sweep.py --scheduler tcp://HOST:8786 --bin /shared/path/ape_experiment

stdlib only (without --scheduler); reads YAML with python3-yaml if present, else a JSON file
(--config x.json).
"""
import argparse
import concurrent.futures as cf
import itertools
import json
import os
import subprocess
import socket
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def default_bin():
    """ape_experiment of the clone's build workspace (scripts/ws names it)."""
    ws = os.environ.get("APE_WS") or subprocess.run(
        ["bash", os.path.join(ROOT, "scripts/ws")], capture_output=True, text=True).stdout.strip()
    return os.path.join(ws, "devel/lib/active_pose_estimation/ape_experiment")
LIST_KEYS = ("observation", "distractors", "n_sim", "particles", "pose_prior", "policy")
POLICIES = ("pomcp", "sweep", "greedy", "oracle")
# The measured times in ape_experiment's CSV rows and JSON summaries: they differ from run to
# run (machine load, which host); every other column is a function of the seed and options
# (no config sets planner.time_budget_ms, so N_sim, not the clock, ends a planning step).
TIMING_COLUMNS = ("mean_planning_ms", "p95_planning_ms", "pose_mean_planning_ms", "wall_s")
TIMING_SUMMARY_KEYS = ("mean_planning_ms", "p95_planning_ms", "mean_pose_planning_ms", "wall_s",
                       "time_s")
KNOWN = {"objects", "phase", "observation", "placement", "distractors", "n_sim",
         "particles", "episodes", "seed", "shards", "search_config", "pose_prior", "policy",
         "start", "continuous", "distractor_colour"}
DISTRACTOR_COLOURS = ("other", "same", "mixed")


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
        p = {"pose_prior": "handoff", "policy": "pomcp"}
        p.update(defaults)
        p.update({k: v for k, v in g.items() if k != "name"})
        lists = [as_list(p[k]) for k in LIST_KEYS]
        for obs, dis, n, k, prior, policy in itertools.product(*lists):
            if prior not in ("handoff", "uniform"):
                sys.exit("sweep.py: group %s: pose_prior %r (handoff, uniform)" % (name, prior))
            if policy not in POLICIES:
                sys.exit("sweep.py: group %s: policy %r (%s)" % (name, policy, ", ".join(POLICIES)))
            if p.get("distractor_colour", "other") not in DISTRACTOR_COLOURS:
                sys.exit("sweep.py: group %s: distractor_colour %r (%s)" % (
                    name, p["distractor_colour"], ", ".join(DISTRACTOR_COLOURS)))
            s = dict(p, observation=obs, distractors=int(dis), n_sim=int(n), particles=int(k),
                     pose_prior=prior, policy=policy, group=name)
            s["objects"] = as_list(p.get("objects") or [])
            # The name of a hand-off setting of the planner stays what it was before pose_prior
            # and policy existed.
            s["name"] = "%s_%s_n%d_k%d_d%d%s%s" % (
                s["phase"].replace("+", "_"), obs, s["n_sim"], s["particles"], s["distractors"],
                "" if prior == "handoff" else "_" + prior,
                "" if policy == "pomcp" else "_" + policy)
            settings.append(s)
    return settings


def quick(settings):
    """A tiny smoke sweep: a few settings per group, 1-2 episodes each; a sharded group keeps
    2 shards, so that the smoke sweep (and the Dask test) also merges shards."""
    out, seen = [], {}
    for s in settings:
        g = s["group"]
        seen[g] = seen.get(g, 0) + 1
        if seen[g] > 2:
            continue
        s = dict(s, episodes=min(int(s["episodes"]), 2 if s["objects"] else 1),
                 shards=min(int(s.get("shards", 1)), 2))
        out.append(s)
    return out


def command(a, s, shard, nshards):
    """ape_experiment's command line for one shard (run_shard adds --csv)."""
    search_config = a.search_config
    if s.get("search_config"):  # a group's own planner settings, relative to the repository
        search_config = os.path.join(ROOT, s["search_config"])
    cmd = [a.bin, "--config", search_config, "--objects", a.objects, "--urdf", a.urdf,
           "--world", a.world, "--phase", s["phase"],
           "--observation", s["observation"], "--placement", str(s["placement"]),
           "--distractors", str(s["distractors"]), "--n-sim", str(s["n_sim"]),
           "--particles", str(s["particles"]), "--episodes", str(s["episodes"]),
           "--seed", str(s["seed"]), "--shard", "%d/%d" % (shard, nshards)]
    if s["phase"] == "search+pose":
        cmd += ["--pose-prior", s["pose_prior"]]
    if s.get("policy", "pomcp") != "pomcp":
        cmd += ["--policy", s["policy"]]
    if s.get("start"):
        cmd += ["--start", str(s["start"])]
    if s.get("continuous"):
        cmd += ["--continuous"]
    if s.get("distractor_colour", "other") != "other":
        cmd += ["--distractor-colour", s["distractor_colour"]]
    for o in s["objects"]:
        cmd += ["--object", str(o)]
    return cmd


def run_shard(cmd, csv_name):
    """Runs one shard, cmd + ["--csv", <a temporary file>], where it is called (this process
    or a Dask worker), and returns its outputs as data: the CSV's text, the JSON summary (the
    last line of stdout), the exit code. Needs only the standard library, so that a Dask
    worker can run it; the binary and configs named in cmd must exist on that host."""
    t0 = time.time()
    host = socket.gethostname()
    if not os.path.exists(cmd[0]):
        return {"rc": 127, "summary": None, "csv_text": "", "wall_s": 0.0, "host": host,
                "stderr": "sweep.py: no ape_experiment at %s on host %s" % (cmd[0], host)}
    env = dict(os.environ)
    # The libraries next to the binary (<lib>/active_pose_estimation/ape_experiment), so a
    # copied binary uses its copied libraries and not those of a rebuilt workspace.
    lib = os.path.dirname(os.path.dirname(os.path.abspath(cmd[0])))
    env["LD_LIBRARY_PATH"] = lib + (":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    with tempfile.TemporaryDirectory(prefix="ape_shard_") as tmp:
        csv = os.path.join(tmp, csv_name)
        p = subprocess.run(cmd + ["--csv", csv], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, env=env)
        csv_text = ""
        if os.path.exists(csv):
            with open(csv) as f:
                csv_text = f.read()
    summary = None
    lines = [l for l in p.stdout.splitlines() if l.strip()]
    if lines:
        try:
            summary = json.loads(lines[-1])
        except ValueError:
            pass
    return {"rc": p.returncode, "summary": summary, "csv_text": csv_text, "host": host,
            "wall_s": time.time() - t0, "stderr": p.stderr[-2000:] if p.returncode else ""}


def run_local(units, jobs):
    """Yields (unit, result) as the shards end, jobs processes at a time on this machine."""
    with cf.ThreadPoolExecutor(max_workers=jobs) as pool:
        futs = {pool.submit(run_shard, u["cmd"], os.path.basename(u["csv"])): u for u in units}
        for fut in cf.as_completed(futs):
            yield futs[fut], fut.result()


def run_dask(units, address):
    """Yields (unit, result) as the shards end on the workers of a Dask scheduler at address
    (or of a LocalCluster of N workers for "local:N"). The results come back as data."""
    from dask.distributed import Client, LocalCluster, as_completed
    cluster = None
    if address.startswith("local:"):
        n = int(address.split(":", 1)[1])
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        address = cluster.scheduler_address
    client = Client(address)
    try:
        # Longest first: units are sorted by cost; a higher priority runs earlier.
        futs = {}
        for rank, u in enumerate(units):
            f = client.submit(run_shard, u["cmd"], os.path.basename(u["csv"]), pure=False,
                              priority=len(units) - rank, key="ape-%s-%d" % (u["key"], u["shard"]))
            futs[f] = u
        for fut in as_completed(list(futs)):
            yield futs[fut], fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def merge_csv(texts, dest):
    """The shards' CSV texts, in shard order, as one CSV: the first header, every row."""
    header, rows = None, []
    for text in texts:
        lines = text.splitlines()
        if not lines:
            continue
        if header is None:
            header = lines[0]
        rows += lines[1:]
    with open(dest, "w") as f:
        f.write((header or "") + "\n")
        for r in rows:
            f.write(r + "\n")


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
    ap.add_argument("--scheduler", metavar="ADDRESS",
                    help="run the shards on the workers of this Dask scheduler (tcp://host:8786), "
                         "or local:N for a LocalCluster of N workers; default: local processes "
                         "(--jobs)")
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
            csv = os.path.join(d, "%s.part%d.csv" % (s["name"], i))
            units.append({"setting": s, "shard": i, "nshards": n, "csv": csv,
                          "key": s["group"] + "/" + s["name"],
                          "cmd": command(a, s, i, n)})  # run_shard adds --csv
    if a.dry_run:
        for u in units:
            print(" ".join(u["cmd"] + ["--csv", u["csv"]]))
        return
    # Longest first (pose and large N_sim * K), so that the pool ends together.
    def cost(u):
        s = u["setting"]
        nobj = len(s["objects"]) or 7
        return (5 if "pose" in s["phase"] else 1) * nobj * s["episodes"] * (1 + s["n_sim"] * s["particles"] / 4e4) / u["nshards"]
    units.sort(key=cost, reverse=True)

    where = ("scheduler %s" % a.scheduler) if a.scheduler else ("%d jobs" % a.jobs)
    print("sweep: %d settings, %d runs, world %s, %s, out %s" %
          (len(settings), len(units), a.world, where, a.out), flush=True)
    t0 = time.time()
    results, failed = {}, 0
    runner = run_dask(units, a.scheduler) if a.scheduler else run_local(units, a.jobs)
    for done, (u, r) in enumerate(runner, 1):
        s, i, n = u["setting"], u["shard"], u["nshards"]
        results.setdefault(u["key"], []).append((i, r))
        sm = r["summary"] or {}
        status = "ok" if r["rc"] == 0 else "FAILED rc=%d" % r["rc"]
        if r["rc"]:
            failed += 1
        print("[%3d/%d %6.1fs] %-10s %-40s shard %d/%d %5.1fs  %s  success %s  steps %s%s" % (
            done, len(units), time.time() - t0, s["group"], s["name"], i, n, r["wall_s"], status,
            sm.get("success_rate"), sm.get("mean_steps"),
            ("  on " + r["host"]) if a.scheduler else ""), flush=True)
        if r["rc"]:
            print(r["stderr"], file=sys.stderr)
    wall = time.time() - t0

    record = {"world": a.world, "jobs": a.jobs, "scheduler": a.scheduler, "wall_s": wall,
              "quick": a.quick,
              "config": os.path.relpath(a.config, ROOT) if a.config.startswith(ROOT) else a.config,
              "bin": a.bin, "started": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(t0)),
              "settings": []}
    for s in settings:
        key = s["group"] + "/" + s["name"]
        parts = sorted(results.get(key, []), key=lambda x: x[0])
        d = os.path.join(a.out, s["group"])
        merge_csv([r["csv_text"] for _, r in parts], os.path.join(d, s["name"] + ".csv"))
        with open(os.path.join(d, s["name"] + ".json"), "w") as f:
            json.dump([r["summary"] for _, r in parts], f)
        rec = dict(s, csv=os.path.join(s["group"], s["name"] + ".csv"),
                   wall_s=sum(r["wall_s"] for _, r in parts),
                   ok=all(r["rc"] == 0 for _, r in parts))
        if a.scheduler:
            rec["hosts"] = sorted({r["host"] for _, r in parts})
        record["settings"].append(rec)
    # Where the time went: the episodes' parts (ape_experiment's time_s) summed over every
    # shard, and the shards' processes (their wall time, start-up and writing included).
    parts_s = {}
    for rs in results.values():
        for _, r in rs:
            for k, v in ((r["summary"] or {}).get("time_s") or {}).items():
                parts_s[k] = parts_s.get(k, 0.0) + v
    record["time_s"] = dict(parts_s, processes=sum(r["wall_s"] for rs in results.values()
                                                   for _, r in rs))
    record["episodes"] = sum((r["summary"] or {}).get("episodes", 0)
                             for rs in results.values() for _, r in rs)
    with open(os.path.join(a.out, "sweep.json"), "w") as f:
        json.dump(record, f, indent=1)
    print("sweep: done, %d settings, %d episodes, %d failed runs, total wall time %.1f s "
          "(%.1f min), %s" % (len(settings), record["episodes"], failed, wall, wall / 60, where))
    if parts_s:
        print("sweep: process time %.0f s, of which episodes %.0f s: %s" % (
            record["time_s"]["processes"], parts_s.get("episodes", 0.0),
            ", ".join("%s %.0f" % (k, v) for k, v in sorted(parts_s.items(), key=lambda x: -x[1])
                      if k != "episodes")))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
