#!/usr/bin/env python3
"""The results table of docs/steersuite.md (issue 11): runs every public SteerSuite test case
(testcases/ and more/) with both steering modes through `geppetto steersuite --results` and prints
a Markdown table. Cases with more than --large agents are cut at --cut simulated seconds (marked),
except those named in --to-limit, which run to their time limit like the small ones.
--keep DIR keeps each run's --results JSON (and the command's output) there; with --resume, a run
whose results are there already is not repeated (a stopped run is finished later by the same
binary). --from DIR prints the table from such a directory without running anything (cases not
there are reported as not run). --seeds S ... also runs every small case (at most --large agents)
with each of those scene seeds in both modes and prints the mean composite01 and its range: the
attention mode's draws (monitor requests, undirected looks) change the outcome of the dense
symmetric cases a lot from one seed to another.

usage: tests/cli/steersuite_table.py BUILD/src/geppetto [--shared DIR] [--large N] [--cut S] [--jobs J]
                                     [--skip FILE ...] [--only FILE ...] [--to-limit FILE ...]
                                     [--keep DIR [--resume] | --from DIR] [--seeds S ...]
"""
import argparse, json, os, subprocess, sys, tempfile
from concurrent.futures import ThreadPoolExecutor

ap = argparse.ArgumentParser()
ap.add_argument("geppetto")
ap.add_argument("--shared", default=os.environ.get("GEPPETTO_SHARED",
                os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared")))
ap.add_argument("--large", type=int, default=150, help="agents above this are cut")
ap.add_argument("--cut", type=float, default=20.0, help="simulated seconds for large cases")
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--only", nargs="*", help="file names (relative to testcases/) to run")
ap.add_argument("--skip", nargs="*", default=[], help="file names (relative to testcases/) not to run")
ap.add_argument("--to-limit", nargs="*", default=[], help="large cases (file names) run to their time limit, not cut")
ap.add_argument("--keep", help="directory to keep each run's results JSON and output in")
ap.add_argument("--from", dest="source", help="print the table from a --keep directory, running nothing")
ap.add_argument("--resume", action="store_true", help="with --keep: runs whose results are already there are not run again")
ap.add_argument("--seeds", nargs="*", type=int, default=[], help="scene seeds to run every small case with as well")
a = ap.parse_args()
root = os.path.join(a.shared, "steersuite", "testcases")
files = sorted(f for f in os.listdir(root) if f.endswith(".xml") and f != "TestCaseSchema.xsd")
files += sorted("more/" + f for f in os.listdir(os.path.join(root, "more")) if f.endswith(".xml"))
if a.only: files = [f for f in files if f in a.only]
files = [f for f in files if f not in a.skip]
tmp = a.source or a.keep or tempfile.mkdtemp(prefix="gp_steer_table_")
os.makedirs(tmp, exist_ok=True)

def agents(f):
    out = subprocess.run([a.geppetto, "steersuite", os.path.join(root, f), "--convert-only"],
                         capture_output=True, text=True, check=True).stdout
    n = int(out.split("agents: ")[1].split()[0]) + int(out.split("emitters: ")[1].split()[0])
    return n, float(out.split("limit: ")[1].split()[0])

def one(job):
    f, mode, n, seed = job
    cut = n > a.large and f not in a.to_limit
    res = os.path.join(tmp, f.replace("/", "_") + "." + mode + ("" if seed is None else ".s%d" % seed) +
                       (".cut%g" % a.cut if cut else "") + ".json")
    if a.source or (a.resume and os.path.exists(res)):
        if a.resume and not a.source: print("resumed: " + res, file=sys.stderr)
        return (f, mode, seed, json.load(open(res)) if os.path.exists(res) else {"error": "not run"})
    cmd = [a.geppetto, "steersuite", os.path.join(root, f), "--steering", mode, "--results", res]
    if seed is not None: cmd += ["--seed", str(seed)]
    if cut: cmd += ["--max-seconds", str(a.cut)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if a.keep:
        with open(res[:-5] + ".out", "w") as o: o.write(p.stdout + p.stderr)
    if p.returncode != 0: return (f, mode, seed, {"error": p.stderr.strip().splitlines()[-1] if p.stderr else "exit %d" % p.returncode})
    return (f, mode, seed, json.load(open(res)))

counts, limits = {}, {}
for f in files: counts[f], limits[f] = agents(f)
# Cheapest cases first (agents x simulated seconds), both modes of a case one after the other, so
# that a run stopped part way (see --keep) has the most cases.
order = sorted(files, key=lambda f: counts[f] * (a.cut if counts[f] > a.large and f not in a.to_limit else limits[f]))
jobs = [(f, m, counts[f], None) for f in order for m in ("attention", "detour")]
small = [f for f in order if counts[f] <= a.large]
jobs += [(f, m, counts[f], s) for s in a.seeds for f in small for m in ("attention", "detour")]
with ThreadPoolExecutor(a.jobs) as ex: results = list(ex.map(one, jobs))
r = {(f, m): j for f, m, s, j in results if s is None}
rs = {(f, m, s): j for f, m, s, j in results if s is not None}

def cell(j):
    if "error" in j: return ("error: " + j["error"], "", "", "", "")
    per = ",".join(str(x["collisions"]) for x in j["per_agent"]) if len(j["per_agent"]) <= 6 else "%d agents" % j["agents_colliding"]
    reached = "%d/%d" % (j["reached"], j["agents"])
    cut = " (cut %g s)" % j["simulated_seconds"] if j["stopped_early"] else ""
    return (reached + cut, "%d (%s)" % (j["collisions"], per), "%.1f" % j["mean_finish_time"] if j["reached"] else "-",
            "%.1f" % j["composite01"], "%.0f" % j["us_per_actor_frame"])

print("| case | agents | attention: reached | collisions (per agent) | mean time s | composite01 | us/actor-frame"
      " | detour: reached | collisions (per agent) | mean time s | composite01 | us/actor-frame |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
sums = {}  # "small" / "large": [attention, detour, cases, cases within 20%]
for f in files:
    A, D = r[(f, "attention")], r[(f, "detour")]
    print("| %s | %d | %s | %s |" % (f, counts[f], " | ".join(cell(A)), " | ".join(cell(D))))
    if "error" not in A and "error" not in D and not A["stopped_early"] and not D["stopped_early"]:
        s = sums.setdefault("large" if counts[f] > a.large else "small", [0.0, 0.0, 0, 0])
        s[0] += A["composite01"]; s[1] += D["composite01"]; s[2] += 1
        s[3] += A["composite01"] <= 1.2 * D["composite01"]
print()
total = [sum(s[k] for s in sums.values()) for k in range(4)]
for name, s in sorted(sums.items(), reverse=True) + ([("all", total)] if len(sums) > 1 else []):
    print("Sum of composite01 over the %d %s cases run to the end in both modes: attention %.1f, detour %.1f (ratio %.3f); "
          "attention within 20%% of detour or better on %d of them." % (s[2], name, s[0], s[1], s[0] / s[1] if s[1] else float("nan"), s[3]))
ca = cd = 0.0
cut = within = 0
for f in files:
    A, D = r[(f, "attention")], r[(f, "detour")]
    if "error" in A or "error" in D or not (A["stopped_early"] or D["stopped_early"]): continue
    ca += A["composite01"]; cd += D["composite01"]; cut += 1
    within += A["composite01"] <= 1.2 * D["composite01"]
if cut:
    print()
    print("Cases cut at %g s (%d): composite01 over the cut summed: attention %.1f, detour %.1f (ratio %.3f); "
          "attention within 20%% of detour or better on %d of them." % (a.cut, cut, ca, cd, ca / cd if cd else float("nan"), within))

wall = {m: sum(r[(f, m)].get("wall_seconds", 0) for f in files) for m in ("attention", "detour")}
print()
print("Wall time of the runs (stepping only): attention %.1f s, detour %.1f s." % (wall["attention"], wall["detour"]))
missing = [f for f in files if "error" in r[(f, "attention")] or "error" in r[(f, "detour")]]
if missing: print("Not run or failed in at least one mode: " + ", ".join(missing))

if a.seeds:
    print()
    print("Small cases over the scene seeds %s: composite01 mean (min-max) and agents reached (mean):" % " ".join(map(str, a.seeds)))
    print()
    print("| case | agents | attention composite01 | reached | detour composite01 | reached |")
    print("|---|---|---|---|---|---|")
    ma = md = 0.0
    within = complete = 0
    for f in files:
        if counts[f] > a.large: continue
        row, means = [], []
        for m in ("attention", "detour"):
            js = [rs[(f, m, s)] for s in a.seeds if "error" not in rs[(f, m, s)]]
            if len(js) < len(a.seeds):
                row += ["error or not run in %d of %d" % (len(a.seeds) - len(js), len(a.seeds)), ""]
                continue
            c = [j["composite01"] for j in js]
            means.append(sum(c) / len(c))
            row += ["%.1f (%.1f-%.1f)" % (means[-1], min(c), max(c)), "%.1f/%d" % (sum(j["reached"] for j in js) / len(js), counts[f])]
        print("| %s | %d | %s |" % (f, counts[f], " | ".join(row)))
        if len(means) == 2:
            ma += means[0]; md += means[1]; complete += 1; within += means[0] <= 1.2 * means[1]
    print()
    print("Sum of the mean composite01 over the %d small cases: attention %.1f, detour %.1f (ratio %.3f); "
          "attention within 20%% of detour or better on %d of them." % (complete, ma, md, ma / md if md else float("nan"), within))

# The ten target cases: the attention actors all reach their goals with no more collisions
# than DetourCrowd's.
targets = ["oncoming-1.xml", "oncoming-3.xml", "oncoming-obstacle.xml", "crossing-1.xml", "crossing-3.xml",
           "crossing-5.xml", "crossing-obstacle.xml", "simple-2.xml", "simple-obstacle-1.xml", "curves.xml"]
met = []
print()
for f in targets:
    if (f, "attention") not in r: continue
    A, D = r[(f, "attention")], r[(f, "detour")]
    ok = "error" not in A and "error" not in D and A["reached"] == A["agents"] and A["collisions"] <= D["collisions"]
    met.append(ok)
    print("target %s: attention %s/%s reached, %s collisions; detour %s: %s" % (
        f, A.get("reached"), A.get("agents"), A.get("collisions"), D.get("collisions"), "met" if ok else "NOT met"))
if met: print("targets met: %d of %d" % (sum(met), len(met)))
