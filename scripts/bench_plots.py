#!/usr/bin/python3
"""Draws the figures of BENCHMARKS.md from isocut-bench's CSV results.

    isocut-bench all            # writes bench/results/*.csv
    scripts/bench_plots.py      # writes docs/figures/*.png

Only Debian's python3-matplotlib is needed. A figure whose CSV is missing is
skipped with a message, so a partial run still plots what it has.
"""
import argparse
import csv
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(results, name):
    path = os.path.join(results, name + ".csv")
    if not os.path.exists(path):
        print(f"bench_plots: {path} missing, skipping", file=sys.stderr)
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    try:
        return float(row[key])
    except (KeyError, ValueError, TypeError):
        return float("nan")


def err(rows, key):
    """Asymmetric error bars (median to min, max to median) where the CSV has them."""
    lo = [num(r, key) - num(r, key + "_min") for r in rows]
    hi = [num(r, key + "_max") - num(r, key) for r in rows]
    return [lo, hi]


def save(fig, out, name):
    path = os.path.join(out, name + ".png")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print("wrote", path)


def traversal_sparsity(results, out):
    rows = read(results, "traversal_sparsity")
    if not rows:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, mode in zip(axes, ["first hit", "all hits"]):
        rs = sorted([r for r in rows if r["mode"] == mode], key=lambda r: num(r, "transverse %"))
        x = [num(r, "transverse %") for r in rs]
        for key, label in [("flat ms", "flat DDA"), ("hdda ms", "hierarchical DDA")]:
            ax.errorbar(x, [num(r, key) for r in rs], yerr=err(rs, key), marker="o", capsize=2, label=label)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("transverse cubes, % of the domain")
        ax.set_ylabel("ms per frame")
        ax.set_title(mode)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    save(fig, out, "traversal_sparsity")


def traversal_size(results, out):
    rows = read(results, "traversal_size")
    if not rows:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, mode in zip(axes, ["first hit", "all hits"]):
        for shape, style in [("torus", "-"), ("noise", "--")]:
            rs = [r for r in rows if r["mode"] == mode and r["volume"].startswith(shape)]
            x = [int(re.search(r"res=(\d+)", r["volume"]).group(1)) for r in rs]
            for key, label in [("flat ms", "flat"), ("hdda ms", "hdda")]:
                ax.errorbar(x, [num(r, key) for r in rs], yerr=err(rs, key), marker="o", linestyle=style,
                            capsize=2, label=f"{shape}, {label}")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xlabel("volume edge n (n³ voxels)")
        ax.set_ylabel("ms per frame")
        ax.set_title(mode)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    save(fig, out, "traversal_size")


def accuracy(results, out):
    rows = read(results, "accuracy")
    pareto = read(results, "accuracy_pareto")
    if not rows or not pareto:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    ax = axes[0]
    for r in pareto:
        x, y = num(r, "total ms"), max(num(r, "rms vs trilinear"), 1e-9)
        ax.scatter([x], [y], s=40)
        ax.annotate(r["finder"], (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_yscale("log")
    ax.set_xlabel("ms per frame, summed over the fields")
    ax.set_ylabel("RMS depth error vs trilinear (voxels)")
    ax.set_title("error against time (pooled)")
    ax.grid(True, which="both", alpha=0.3)
    ax = axes[1]
    fields = sorted({r["field"] for r in rows})
    for f in fields:
        rs = [r for r in rows if r["field"] == f]
        ax.plot([num(r, "ms (paper n)") for r in rs], [max(num(r, "rms vs analytic"), 1e-9) for r in rs],
                marker="o", label=f)
        for r in rs:
            ax.annotate(r["finder"], (num(r, "ms (paper n)"), max(num(r, "rms vs analytic"), 1e-9)), fontsize=6)
    ax.set_yscale("log")
    ax.set_xlabel("ms per frame")
    ax.set_ylabel("RMS depth error vs analytic (voxels)")
    ax.set_title("per field, against the analytic surface")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out, "accuracy_pareto")


def effects(results, out):
    rows = read(results, "effects")
    if not rows:
        return
    rs = [r for r in rows if num(r, "× bare") == num(r, "× bare")]
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(rs) + 1))
    ax.barh([r["effect"] for r in rs], [num(r, "× bare") for r in rs])
    ax.invert_yaxis()
    ax.axvline(1.0, color="k", linewidth=0.8)
    ax.set_xlabel("time relative to the bare cast")
    ax.grid(True, axis="x", alpha=0.3)
    save(fig, out, "effects")


def scaling(results, out):
    img = read(results, "scaling_image")
    vol = read(results, "scaling_volume")
    if not img or not vol:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    ax = axes[0]
    ax.errorbar([num(r, "pixels") for r in img], [num(r, "ms") for r in img], yerr=err(img, "ms"), marker="o",
                capsize=2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("pixels")
    ax.set_ylabel("ms per frame")
    ax.set_title("image size (CThead)")
    ax.grid(True, which="both", alpha=0.3)
    ax = axes[1]
    rs = [r for r in vol if r["volume"].startswith("torus")]
    for key, label in [("flat ms", "flat"), ("hdda ms", "hdda"), ("auto ms", "auto")]:
        ax.errorbar([num(r, "voxels") for r in rs], [num(r, key) for r in rs], yerr=err(rs, key), marker="o",
                    capsize=2, label="torus, " + label)
    ct = [r for r in vol if not r["volume"].startswith("torus")]
    ax.scatter([num(r, "voxels") for r in ct], [num(r, "flat ms") for r in ct], marker="s", color="k",
               label="CThead, x1 and x2 (flat)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("voxels")
    ax.set_ylabel("ms per frame")
    ax.set_title("volume size")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out, "scaling")


def sparse(results, out):
    rows = read(results, "scaling_sparse")
    if not rows:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    ax = axes[0]
    for key, label in [("renderer MB", "renderer (grid + masks)"), ("grid MB", "grid memUsage"),
                       ("peak RSS MB", "isocut-render peak RSS")]:
        ax.plot([num(r, "active voxels") for r in rows], [num(r, key) for r in rows], marker="o", label=label)
    box = [num(r, "box voxels") * 4 / 2**20 for r in rows]
    ax.plot([num(r, "active voxels") for r in rows], box, linestyle="--", color="gray",
            label="a dense float copy of the box")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("active voxels (level-set sphere's narrow band)")
    ax.set_ylabel("MB")
    ax.set_title("memory follows the surface, not the box")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax = axes[1]
    ax.errorbar([num(r, "R") for r in rows], [num(r, "cast ms") for r in rows], yerr=err(rows, "cast ms"),
                marker="o", capsize=2, label="cast 1024²")
    ax.plot([num(r, "R") for r in rows], [num(r, "open s") * 1e3 for r in rows], marker="s", label="open")
    ax.plot([num(r, "R") for r in rows], [num(r, "read s") * 1e3 for r in rows], marker="^",
            label="OpenVDB read alone")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("sphere radius R (voxels)")
    ax.set_ylabel("ms")
    ax.set_title("time against extent")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out, "scaling_sparse")


def bricks(results, out):
    rows = read(results, "bricks")
    if not rows:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    names = []
    for r in rows:
        if r["dataset"] not in names:
            names.append(r["dataset"])
    balance = lambda r: r.get("balance") or "work"  # CSVs before the balance column: work
    # A shape "nx×ny×nz" cut along at most one axis is a slab (CSVs before the
    # shape column: slabs).
    slab = lambda r: sum(int(x) > 1 for x in (r.get("shape") or "1×1×1").split("×")) <= 1

    def series(rs, want, shape):
        # Per brick count, the row of that balance and shape; where the grid
        # is the slab (a prime count) the slab's row stands for it.
        out = []
        for n in sorted({num(r, "bricks") for r in rs}):
            at = [r for r in rs if num(r, "bricks") == n and (balance(r) == want or n == 1)]
            pick = [r for r in at if slab(r) == (shape == "slab")] or [r for r in at if slab(r)]
            if pick:
                out.append(pick[0])
        return out

    have_grids = any(not slab(r) for r in rows)
    for i, name in enumerate(names):
        colour = f"C{i}"
        rs = [r for r in rows if r["dataset"] == name]
        work = series(rs, "work", "grid" if have_grids else "slab")
        axes[0].plot([num(r, "bricks") for r in work], [num(r, "model speed-up") for r in work], marker="o",
                     color=colour, label=name)
        if "largest / (1/N)" in rs[0]:
            for shape, style in (("slab", "--"), ("grid", "-")):
                if shape == "grid" and not have_grids:
                    continue
                part = series(rs, "memory", shape)
                axes[1].plot([num(r, "bricks") for r in part], [num(r, "largest / (1/N)") for r in part],
                             marker="o", linestyle=style, color=colour, label=f"{name}, {shape}s")
    top = max(num(r, "bricks") for r in rows)
    axes[0].plot([1, top], [1, top], color="grey", linestyle=":", label="ideal")
    axes[0].set_xlabel("bricks (nodes)")
    axes[0].set_ylabel("modelled speed-up over one process")
    axes[0].set_title("model of N nodes (bricks by work; 100 Gb/s link)")
    axes[1].axhline(1.5, color="grey", linestyle=":", label="target (1.5)")
    axes[1].set_xlabel("bricks")
    axes[1].set_ylabel("largest brick's memory / (whole / N)")
    axes[1].set_title("the largest brick against an even share (by memory)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[1].legend(fontsize=6, ncol=2)
    save(fig, out, "bricks")


def rank_memory(results, out):
    rows = read(results, "rank_memory")
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    shape = lambda r: "slabs" if sum(int(x) > 1 for x in r["bricks"].split("x")) <= 1 and num(r, "ranks") > 2 \
        else "grid"
    for how, colour in (("box read", "C0"), ("OpenVDB clip", "C3")):
        for kind, style in (("grid", "-"), ("slabs", "--")):
            rs = [r for r in rows if r["read"] == how and (shape(r) == kind or num(r, "ranks") == 2)]
            if len(rs) < 2:
                continue
            ax.plot([num(r, "ranks") for r in rs], [num(r, "largest / bound") for r in rs], marker="o",
                    linestyle=style, color=colour, label=f"{how}, {kind}")
    ax.axhline(1.0, color="grey", linestyle=":", label="bound")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("ranks")
    ax.set_ylabel("largest rank's peak RSS above baseline / bound")
    ax.set_title("memory per rank, level-set sphere R = 500 (.vdb)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out, "rank_memory")


def cast_parts(results, out):
    """The cast image in Embree frames, part by part: each part is the difference of neighbouring columns."""
    rows = read(results, "mesh_route_frame")
    if not rows or "walk to first hit" not in rows[0]:
        return
    labels = [f"{r['dataset']} {r['image']}" for r in rows]
    emb = [num(r, "Embree shaded") for r in rows]
    levels = [[num(r, k) / e for k in ("walk to first cube", "walk to first hit", "cast unshaded", "cast image")]
              for r, e in zip(rows, emb)]
    parts = (("walk to the first transverse cube (set-up, DDA, its corners)", "C0"),
             ("on to the first hit (finder, later cubes)", "C1"),
             ("the cast image's own per-pixel work (cut, shader, pixel)", "C4"),
             ("shading (normal, Blinn-Phong)", "C2"))
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(rows) + 2.0))
    left = [0.0] * len(rows)
    for i, (label, colour) in enumerate(parts):
        width = [max(0.0, lv[i] - (lv[i - 1] if i else 0.0)) for lv in levels]
        ax.barh(labels, width, left=left, color=colour, label=label)
        left = [a + b for a, b in zip(left, width)]
    ax.axvline(1.0, color="k", linewidth=0.8, label="Embree's shaded frame on the mesh")
    ax.axvline(1.5, color="C3", linestyle="--", linewidth=1.0, label="issue 15's target (1.5x)")
    ax.invert_yaxis()
    ax.set_xlabel("time in Embree shaded frames (medians of interleaved rounds)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2)
    save(fig, out, "cast_parts")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--results", default="bench/results")
    p.add_argument("--out", default="docs/figures")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for fn in (traversal_sparsity, traversal_size, accuracy, effects, scaling, sparse, bricks, rank_memory,
               cast_parts):
        fn(a.results, a.out)


if __name__ == "__main__":
    main()
