#!/usr/bin/env python3
"""The thesis's Table 7.1, measured: runs every row of it in ONE benchmark process (so ratios between
rows hold on a noisy machine) and prints the table as Markdown, with the thesis's figure, ours, the
speed-up over the thesis's 1999 workstation and the target.

    python3 scripts/table71.py [--bench build/tests/geppetto_bench] [--json OUT.json]

Prints the machine (CPU model, load average) and the commit with the table, for docs/performance.md.
"""
import argparse
import json
import os
import platform
import subprocess
import sys

ROWS = [
    "BM_PlainPlayback/catch", "BM_CompetenceFrame/catch", "BM_CompetenceStart/catch", "BM_CompetenceStart/shelf",
    "BM_StreetWithoutActor", "BM_WalkCurveFollowing", "BM_StreetWithActors",
    "BM_NavigationStreet/1/1", "BM_NavigationForest/1/1",
    "BM_NavigationStreet/1000/1", "BM_NavigationForest/1000/1",
    "BM_NavigationForest/100/1", "BM_NavigationForest/100/0",
    "BM_AttentionPerActorFrame/100", "BM_AttentionPerActorFrame/10000",
    "BM_ScrubToCachedFrame/100", "BM_ScrubToCachedFrame/1000",
]


def run(bench, extra):
    # Anchored names: one regex of alternatives, each a benchmark's full name (with its suffixes).
    pattern = "^(" + "|".join(ROWS) + ")(/iterations:[0-9]+)?(/manual_time)?$"
    cmd = [bench, "--benchmark_filter=" + pattern, "--benchmark_format=json"] + extra
    out = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(out)


def us(b):
    """A benchmark's time per iteration in microseconds: the CPU time of its thread (one core's
    cost, which other processes on the machine inflate less than the wall clock)."""
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b["time_unit"]]
    return b["cpu_time"] * scale


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=os.path.join(os.path.dirname(__file__), "..", "build", "tests", "geppetto_bench"))
    ap.add_argument("--json", help="also write the raw benchmark output here")
    ap.add_argument("extra", nargs="*", help="options passed to the benchmark program")
    args = ap.parse_args()
    if not os.path.exists(args.bench):
        sys.exit(f"table71: {args.bench}: no benchmark program (build the project first)")
    data = run(args.bench, args.extra)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(data, f, indent=1)
    by = {}
    for b in data["benchmarks"]:
        name = b["name"].replace("/iterations:40", "").replace("/iterations:5", "").replace("/manual_time", "")
        by[name] = b
    missing = [r for r in ROWS if r not in by]
    if missing:
        sys.exit("table71: rows missing from the run: " + ", ".join(missing))

    def c(name, counter):
        return by[name][counter]

    play, comp = us(by["BM_PlainPlayback/catch"]), us(by["BM_CompetenceFrame/catch"])
    start_catch, start_shelf = us(by["BM_CompetenceStart/catch"]), us(by["BM_CompetenceStart/shelf"])
    nav1 = c("BM_NavigationStreet/1/1", "us_per_actor_frame_cpu")
    nav1f = c("BM_NavigationForest/1/1", "us_per_actor_frame_cpu")
    nav1k = c("BM_NavigationStreet/1000/1", "us_per_actor_frame_cpu")
    nav1kf = c("BM_NavigationForest/1000/1", "us_per_actor_frame_cpu")
    nav1k_total = c("BM_NavigationStreet/1000/1", "us_per_actor_frame_total_cpu")
    nav1kf_total = c("BM_NavigationForest/1000/1", "us_per_actor_frame_total_cpu")
    gate_on, gate_off = c("BM_NavigationForest/100/1", "us_per_actor_frame_cpu"), c("BM_NavigationForest/100/0", "us_per_actor_frame_cpu")
    obj100, obj10k = c("BM_AttentionPerActorFrame/100", "us_per_actor_frame_cpu"), c("BM_AttentionPerActorFrame/10000", "us_per_actor_frame_cpu")
    scrub100, scrub1k = us(by["BM_ScrubToCachedFrame/100"]), us(by["BM_ScrubToCachedFrame/1000"])
    cache = c("BM_StreetWithActors", "cache_bytes_per_actor_frame")
    raw = c("BM_StreetWithActors", "raw_bytes_per_actor_frame")

    def ms(x):
        return f"{x / 1000:.3f} ms" if x >= 100 else f"{x:.2f} µs"

    def met(ok):
        return "met" if ok else "**missed**"

    rows = [
        ("catch motion (playback only), per frame", "1.05 ms", ms(play), f"{1050 / play:.0f}×", "— (reference)", ""),
        ("catch competence, per frame", "3.45 ms", f"{ms(comp)} (overhead {comp - play:.2f} µs)", f"{3450 / comp:.0f}×",
         "overhead under 5 µs", met(comp - play < 5)),
        ("catch preprocessing (start)", "15.6 ms", f"{ms(start_catch)} (shelf, two windowed points: {ms(start_shelf)})",
         f"{15600 / start_catch:.0f}×", "under 0.5 ms", met(max(start_catch, start_shelf) < 500)),
        ("walk scene without actor, per frame", "1.74 ms", ms(us(by["BM_StreetWithoutActor"])),
         f"{1740 / us(by['BM_StreetWithoutActor']):.0f}×", "— (reference)", ""),
        ("walk motion (curve following only), per frame", "2.32 ms", ms(us(by["BM_WalkCurveFollowing"])),
         f"{2320 / us(by['BM_WalkCurveFollowing']):.0f}×", "—", ""),
        ("navigation with attention, per actor-frame (street / forest, 1 actor)", "2.91 ms", f"{nav1:.1f} / {nav1f:.1f} µs",
         f"{2910 / nav1:.0f}×", "under 20 µs", met(max(nav1, nav1f) < 20)),
        ("navigation, 1,000 actors, per frame (street / forest)", "not feasible",
         f"{nav1k:.1f} / {nav1kf:.1f} ms (whole frame {nav1k_total:.1f} / {nav1kf_total:.1f} ms)", "—",
         "under 20 ms on one core", met(max(nav1k_total, nav1kf_total) < 20)),
        ("navigation with attention gating off (100 actors, forest)", "—", f"{gate_off:.1f} vs {gate_on:.1f} µs per actor-frame",
         f"{gate_off / gate_on:.2f}× the gated cost", "reported as a ratio", ""),
        ("10,000 objects vs 100 objects, per actor-frame", "—", f"{obj10k:.2f} vs {obj100:.2f} µs", f"{obj10k / obj100:.2f}×",
         "under 2×", met(obj10k / obj100 < 2)),
        ("scrub to a cached frame (100 / 1,000 frames computed)", "—", f"{ms(scrub100)} / {ms(scrub1k)}",
         f"{scrub1k / scrub100:.2f}× (1,000 vs 100)", "under 1 ms, independent of frames computed",
         met(max(scrub100, scrub1k) < 1000 and scrub1k / scrub100 < 1.5)),
        ("cache memory per actor-frame (street)", "—", f"{cache:.0f} B ({raw:.0f} B uncoded)", "—", "under 2 KB",
         met(cache < 2048)),
    ]
    ctx = data.get("context", {})
    commit = subprocess.run(["git", "-C", os.path.dirname(os.path.abspath(__file__)), "rev-parse", "--short", "HEAD"],
                            stdout=subprocess.PIPE, text=True).stdout.strip()
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    print(f"Measured at commit {commit} on {cpu}, {ctx.get('num_cpus', '?')} cores, load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())} (one run of geppetto_bench, {ctx.get('date', '')}).")
    print()
    print("| row | thesis (SGI Octane, 195 MHz R12000) | measured | vs the thesis | target | |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print("| " + " | ".join(r) + " |")


if __name__ == "__main__":
    main()
