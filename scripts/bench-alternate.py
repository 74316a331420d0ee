#!/usr/bin/env python3
"""Old against new: two builds of one google-benchmark binary, run in turn.

    scripts/bench-alternate.py OLD/bench_extract NEW/bench_extract \\
        --rounds 5 --filter 'DepthBuffersOnly|ExtractKeep/' -- --benchmark_min_time=0.5

Runs OLD, NEW, OLD, NEW, ... (--rounds pairs; the first binary of each round
alternates, so neither always runs on a cache or a clock the other warmed),
and prints per benchmark the median over rounds of that round's real time
new/old, with the lowest and highest round ratio. Times on a shared machine
drift from minute to minute; a ratio of neighbouring runs drifts far less,
so only ratios are reported (BENCHMARKS.md).
"""
import argparse
import json
import statistics
import subprocess
import sys


def run(binary, flt, extra):
    cmd = [binary, "--benchmark_format=json"] + (["--benchmark_filter=" + flt] if flt else []) + extra
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    data = json.loads(out)
    times = {}
    for b in data["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration":
            continue
        times[b["name"]] = b["real_time"]
    return times, data.get("context", {})


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--filter", default="")
    # Everything after -- goes to both binaries.
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1 :] if "--" in argv else []
    a = ap.parse_args(argv[: argv.index("--")] if "--" in argv else argv)
    a.extra = extra

    ratios = {}
    names = []
    contexts = {}
    for r in range(a.rounds):
        order = [("old", a.old), ("new", a.new)]
        if r % 2:
            order.reverse()
        got = {}
        for label, binary in order:
            got[label], contexts[label] = run(binary, a.filter, a.extra)
        for name, t_new in got["new"].items():
            if name in got["old"]:
                if name not in ratios:
                    ratios[name] = []
                    names.append(name)
                ratios[name].append(t_new / got["old"][name])
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)

    for label in ("old", "new"):
        c = contexts.get(label, {})
        extra = "".join(f", {k} {v}" for k, v in c.items() if k in ("cut SIMD",))
        print(f"# {label}: {c.get('executable', '?')}, load {c.get('load_avg', '?')}{extra}")
    print(f"| benchmark | new/old (median of {a.rounds} rounds) | range |")
    print("|---|---:|---|")
    for name in names:
        rs = ratios[name]
        print(f"| {name} | {statistics.median(rs):.3f} | {min(rs):.3f}–{max(rs):.3f} |")


if __name__ == "__main__":
    main()
