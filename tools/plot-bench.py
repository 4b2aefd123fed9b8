#!/usr/bin/python3
"""Plots and tables from one cort-bench JSON file (--benchmark_out).

    tools/plot-bench.py BENCH.json --out DIR [--update-doc docs/benchmarks.md]

writes, into DIR, one PNG per sweep (bench-objects.png, bench-stages.png, bench-classes.png,
bench-threads.png, bench-sparse.png, bench-paper.png) and tables.md: the paper's execution-time
table beside ours, and each sweep's figures and ratios. Every ratio comes from variants that ran
back to back in the one cort-bench run the file holds. --update-doc replaces the part of a
Markdown file between the lines BEGIN_MARK and END_MARK with tables.md. Runs offline (matplotlib's Agg backend,
no network); exits 1 when the file cannot be read or holds no cort-bench results.
"""

import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)

# Table I of the CORT paper (../shared/paper/cort-paper.tex, t:ex_time), milliseconds, each the
# mean of 50 executions on an i7: per class mean and std for CORT, CORT's match time (its largest
# class), and the monolithic DeepSORT match time and std.
PAPER_TABLE = {
    "(2,2,2)": (1.56, 0.52, 0.91, 0.21, 1.15, 0.58, 1.56, 12.51, 8.27),
    "(3,2,1)": (1.64, 0.27, 0.75, 0.32, 0.66, 0.51, 1.64, 11.67, 6.46),
    "(1,1,4)": (1.26, 0.49, 0.53, 0.22, 1.52, 0.59, 1.52, 11.33, 7.49),
    "(6,0,0)": (1.94, 0.26, 0.0, 0.0, 0.0, 0.0, 1.94, 11.42, 7.31),
    "(0,0,6)": (0.0, 0.0, 0.0, 0.0, 2.27, 0.26, 2.27, 11.83, 6.87),
    "(3,3,3)": (1.63, 0.57, 1.14, 0.33, 1.26, 0.82, 1.63, 19.03, 5.63),
    "(4,4,4)": (2.23, 0.68, 1.86, 0.43, 2.49, 0.75, 2.49, 28.39, 6.80),
}
PAPER_CLASSES = ("car", "bus", "motorbike")
# BM_TrackerFrame's mode argument (tools/cort-bench/paper_bench.cpp, kModes).
PAPER_MODES = ("cort-1thread", "cort-2threads", "monolithic", "iou-only-1thread", "cort-2threads-always-pool")
# cort-bench's cost model (sweep_bench.cpp, timedFrames): microseconds per object and per
# track-detection pair of one class, dense, 1 thread on the reference machine.
COST_PER_OBJECT_US = 0.5
COST_PER_PAIR_US = 0.0165


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot-bench: error: {path}: {e}")
    if not isinstance(data, dict) or not isinstance(data.get("benchmarks"), list):
        sys.exit(f"plot-bench: error: {path}: not a Google Benchmark JSON file (no 'benchmarks' list)")
    return data


def skipped(b):
    """Why a run did not happen, or None (Google Benchmark 1.7: error_occurred; 1.8: skipped)."""
    if b.get("error_occurred") or b.get("skipped"):
        return b.get("error_message") or b.get("skip_message") or "skipped"
    return None


def results(benchmarks):
    """One result per benchmark: the median aggregate when it ran with --benchmark_repetitions
    (its counters are the medians too), else its single run."""
    medians = {b.get("run_name") for b in benchmarks
               if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median"}
    chosen = []
    for b in benchmarks:
        if b.get("run_type", "iteration") == "aggregate":
            if b.get("aggregate_name") == "median":
                chosen.append(dict(b, name=b.get("run_name", b["name"])))
        elif b.get("run_name", b["name"]) not in medians:
            chosen.append(dict(b, name=b.get("run_name", b["name"])))
    return chosen


def sweep_runs(benchmarks):
    """BM_Sweep/<sweep>/key:value/... as dicts: the name's fields, the counters, and real_us."""
    runs = []
    for b in benchmarks:
        parts = b["name"].split("/")
        if len(parts) < 3 or parts[0] != "BM_Sweep":
            continue
        run = {"sweep": parts[1], "skipped": skipped(b), "bench": b}
        for part in parts[2:]:
            if ":" in part:
                key, value = part.split(":", 1)
                run[key] = value
        run["n"] = int(run.get("n", 0))
        run["classes"] = int(run.get("classes", 1))
        run["real_us"] = to_us(b.get("real_time", 0.0), b.get("time_unit", "us"))
        runs.append(run)
    return runs


def to_us(value, unit):
    return value * {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}.get(unit, 1.0)


def find(runs, **fields):
    return [r for r in runs if all(r.get(k) == v for k, v in fields.items())]


def one(runs, **fields):
    found = [r for r in find(runs, **fields) if not r["skipped"]]
    return found[0] if found else None


def skip_note(runs, assoc):
    notes = {r["skipped"] for r in runs if r.get("assoc") == assoc and r["skipped"]}
    return sorted(notes)[0] if notes else None


def fmt(x, digits=1):
    if x is None:
        return "–"
    if x >= 100:
        return f"{x:,.0f}"
    return f"{x:.{digits}f}"


def ratio(a, b):
    return a / b if a and b else None


def p50_ratio(a, b):
    """a's median frame over b's, or None."""
    return ratio(a["bench"].get("step_p50_us"), b["bench"].get("step_p50_us")) if a and b else None


def style(assoc, threads):
    colour = {"dense": "tab:blue", "sparse": "tab:orange", "sparse-gated": "tab:green"}.get(assoc, "tab:gray")
    line = {"1": "-", "2": "--", "2-always-pool": ":"}.get(threads, "-.")
    return colour, line


def plot_time_lines(ax, runs, x_key, group_keys):
    """One line per combination of group_keys, the frame time against x_key."""
    combos = sorted({tuple(r.get(k) for k in group_keys) for r in runs if not r["skipped"]})
    for combo in combos:
        sel = sorted((r for r in runs if not r["skipped"] and tuple(r.get(k) for k in group_keys) == combo),
                     key=lambda r: r[x_key])
        fields = dict(zip(group_keys, combo))
        colour, line = style(fields.get("assoc"), fields.get("threads"))
        if fields.get("geometry") == "crowded":
            colour = {"tab:blue": "navy", "tab:orange": "darkred", "tab:green": "darkgreen"}.get(colour, colour)
        if fields.get("dist") == "skewed":
            colour = {"tab:blue": "tab:red", "tab:orange": "tab:purple", "tab:green": "tab:olive"}.get(colour, colour)
        label = ", ".join(f"{v}" if k != "threads" else f"{v} thr" for k, v in fields.items())
        # Bars from the frames' median to their 99th percentile: on a shared machine a few
        # preempted frames make the standard deviation larger than the mean.
        means = [r["real_us"] / 1e3 for r in sel]
        low = [max(0.0, m - r["bench"].get("step_p50_us", r["real_us"]) / 1e3) for m, r in zip(means, sel)]
        high = [max(0.0, r["bench"].get("step_p99_us", r["real_us"]) / 1e3 - m) for m, r in zip(means, sel)]
        ax.errorbar([r[x_key] for r in sel], means, yerr=[low, high],
                    color=colour, linestyle=line, marker="o", markersize=3, capsize=2, label=label)


def note_skips(ax, runs):
    notes = sorted({r["skipped"] for r in runs if r["skipped"]})
    if notes:
        ax.text(0.01, 0.01, "skipped: " + notes[0][:110], transform=ax.transAxes, fontsize=7, color="gray")


def save(fig, out, name, written):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)


def objects_section(runs, out, written, md):
    sel = find(runs, sweep="objects")
    if not sel:
        return
    fig, ax = plt.subplots(figsize=(8, 5))
    plot_time_lines(ax, sel, "n", ("geometry", "assoc", "threads"))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("objects per frame (20 balanced classes)")
    ax.set_ylabel("Tracker::step per frame (ms): mean, bar p50 to p99")
    ax.set_title("Objects: spread (15360x8640 at 10,000, same density below) and crowded (1242x375)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    note_skips(ax, sel)
    save(fig, out, "bench-objects.png", written)

    md.append("## Objects (20 balanced classes)\n")
    md.append("| geometry | objects | dense 1 thr (ms) | dense 2 thr (ms) | 1/2 thr | 1/2 thr, p50 | sparse 1 thr (ms) | "
              "sparse 2 thr (ms) | dense/sparse (1 thr) |")
    md.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for geometry in ("spread", "crowded"):
        for n in sorted({r["n"] for r in sel if r["geometry"] == geometry}):
            d1 = one(sel, geometry=geometry, n=n, assoc="dense", threads="1")
            d2 = one(sel, geometry=geometry, n=n, assoc="dense", threads="2")
            s1 = one(sel, geometry=geometry, n=n, assoc="sparse", threads="1")
            s2 = one(sel, geometry=geometry, n=n, assoc="sparse", threads="2")
            t = [x["real_us"] / 1e3 if x else None for x in (d1, d2, s1, s2)]
            md.append(f"| {geometry} | {n:,} | {fmt(t[0], 3)} | {fmt(t[1], 3)} | {fmt(ratio(t[0], t[1]), 2)} | "
                      f"{fmt(p50_ratio(d1, d2), 2)} | {fmt(t[2], 3)} | {fmt(t[3], 3)} | {fmt(ratio(t[0], t[2]), 2)} |")
    note = skip_note(sel, "sparse")
    if note:
        md.append(f"\nSparse variants: {note}.")
    md.append("")

    # Where the time goes: each stage's mean per frame (summed over the groups), dense, 1 thread.
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    for ax, geometry in zip(axes, ("spread", "crowded")):
        base = sorted(find(sel, geometry=geometry, assoc="dense", threads="1"), key=lambda r: r["n"])
        base = [r for r in base if not r["skipped"]]
        if not base:
            continue
        xs = [r["n"] for r in base]
        for stage, colour in (("predict", "tab:green"), ("stage1", "tab:blue"), ("stage2", "tab:orange"),
                              ("lifecycle", "tab:red")):
            ax.plot(xs, [r["bench"].get(stage + "_us", 0.0) / 1e3 for r in base], marker="o", markersize=3,
                    color=colour, label=stage)
        ax.plot(xs, [r["real_us"] / 1e3 for r in base], color="black", linestyle="--", label="whole step")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{geometry}: per stage, dense, 1 thread")
        ax.set_xlabel("objects per frame")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("ms per frame")
    axes[0].legend(fontsize=7)
    save(fig, out, "bench-stages.png", written)

    md.append("### Per stage, dense, 1 thread (mean ± sd over frames, µs)\n")
    md.append("| geometry | objects | predict | stage 1 | stage 2 | lifecycle | step |")
    md.append("|---|---:|---:|---:|---:|---:|---:|")
    for geometry in ("spread", "crowded"):
        for r in sorted(find(sel, geometry=geometry, assoc="dense", threads="1"), key=lambda r: r["n"]):
            if r["skipped"]:
                continue
            b = r["bench"]
            cells = [f"{fmt(b.get(s + '_us'))} ± {fmt(b.get(s + '_sd_us'))}"
                     for s in ("predict", "stage1", "stage2", "lifecycle", "step")]
            md.append(f"| {geometry} | {r['n']:,} | " + " | ".join(cells) + " |")
    md.append("")


def classes_section(runs, out, written, md):
    sel = find(runs, sweep="classes")
    if not sel:
        return
    n = sel[0]["n"]
    fig, ax = plt.subplots(figsize=(8, 5))
    plot_time_lines(ax, sel, "classes", ("dist", "assoc", "threads"))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(sorted({r["classes"] for r in sel}))
    ax.get_xaxis().set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.set_xlabel(f"classes ({n:,} objects; skewed: Zipf, class k gets 1/k)")
    ax.set_ylabel("Tracker::step per frame (ms): mean, bar p50 to p99")
    ax.set_title("Classes: the class split, balanced and skewed")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    note_skips(ax, sel)
    save(fig, out, "bench-classes.png", written)

    md.append(f"## Classes ({n:,} objects, spread)\n")
    md.append("| distribution | classes | dense 1 thr (ms) | dense 2 thr (ms) | 1/2 thr | 1/2 thr, p50 | "
              "1 class / this (1 thr) | sparse 1 thr (ms) | dense/sparse (1 thr) |")
    md.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for dist in ("balanced", "skewed"):
        one_class = one(sel, dist=dist, classes=1, assoc="dense", threads="1")
        for c in sorted({r["classes"] for r in sel if r["dist"] == dist}):
            d1 = one(sel, dist=dist, classes=c, assoc="dense", threads="1")
            d2 = one(sel, dist=dist, classes=c, assoc="dense", threads="2")
            s1 = one(sel, dist=dist, classes=c, assoc="sparse", threads="1")
            t = [x["real_us"] / 1e3 if x else None for x in (d1, d2, s1)]
            base = one_class["real_us"] / 1e3 if one_class else None
            md.append(f"| {dist} | {c} | {fmt(t[0], 3)} | {fmt(t[1], 3)} | {fmt(ratio(t[0], t[1]), 2)} | "
                      f"{fmt(p50_ratio(d1, d2), 2)} | {fmt(ratio(base, t[0]), 2)} | {fmt(t[2], 3)} | {fmt(ratio(t[0], t[2]), 2)} |")
    md.append("")


def counts_of(n, classes, dist):
    """The objects per class, as cort-bench's bench_scene.cpp makes them."""
    if dist == "skewed":
        weights = sum(1.0 / k for k in range(1, classes + 1))
        shares = [n * (1.0 / k) / weights for k in range(1, classes + 1)]
        counts = [int(x) for x in shares]
        order = sorted(range(classes), key=lambda i: (-(shares[i] - counts[i]), i))
        for i in order[:n - sum(counts)]:
            counts[i] += 1
        return counts
    counts = [n // classes] * classes
    for c in range(n % classes):
        counts[c] += 1
    return counts


def two_thread_cap(counts):
    """Speed-up bound of whole groups on 2 threads: total work over the best 2-thread makespan
    (groups' work by the cost model; exhaustive over the few groups)."""
    work = [COST_PER_OBJECT_US * c + COST_PER_PAIR_US * c * c for c in counts if c > 0]
    total = sum(work)
    if total == 0 or len(work) < 2:
        return 1.0
    best = total
    for mask in range(1 << len(work)):
        a = sum(w for i, w in enumerate(work) if mask >> i & 1)
        best = min(best, max(a, total - a))
    return total / best


def threads_section(runs, out, written, md):
    sel = find(runs, sweep="threads")
    if not sel:
        return
    fig, ax = plt.subplots(figsize=(8, 5))
    md.append("## Threads (3 classes): 2 threads over 1, side by side\n")
    md.append("| geometry | distribution | association | objects | 1 thr (µs) | 2 thr (µs) | 1/2 thr | 1/2 thr, p50 | "
              "1/2 thr always pool | whole-group cap |")
    md.append("|---|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for geometry, dist, colour in (("spread", "balanced", "tab:blue"), ("spread", "skewed", "tab:red"),
                                   ("crowded", "balanced", "navy")):
        for assoc in ("dense", "sparse", "sparse-gated"):
            here = [r for r in sel if r.get("geometry") == geometry and r["dist"] == dist and r["assoc"] == assoc]
            ns = sorted({r["n"] for r in here if not r["skipped"]})
            xs, ys, ys_p50, ys_pool, caps = [], [], [], [], []
            for n in ns:
                t1 = one(here, n=n, threads="1")
                t2 = one(here, n=n, threads="2")
                tp = one(here, n=n, threads="2-always-pool")
                if not t1 or not t2:
                    continue
                xs.append(n)
                ys.append(t1["real_us"] / t2["real_us"])
                p1, p2 = t1["bench"].get("step_p50_us"), t2["bench"].get("step_p50_us")
                ys_p50.append(p1 / p2 if p1 and p2 else math.nan)
                ys_pool.append(t1["real_us"] / tp["real_us"] if tp else math.nan)
                caps.append(two_thread_cap(counts_of(n, 3, dist)))
                md.append(f"| {geometry} | {dist} | {assoc} | {n:,} | {fmt(t1['real_us'])} | {fmt(t2['real_us'])} | "
                          f"{fmt(ys[-1], 2)} | {fmt(ys_p50[-1], 2)} | {fmt(ys_pool[-1], 2)} | {fmt(caps[-1], 2)} |")
            if not xs:
                continue
            line = "-" if assoc == "dense" else "--"
            ax.plot(xs, ys, color=colour, linestyle=line, marker="o", markersize=3,
                    label=f"{geometry}, {dist}, {assoc}: 1 thr / 2 thr")
            if geometry == "crowded":
                continue  # its cap is the balanced one; fewer lines
            ax.plot(xs, ys_p50, color=colour, linestyle=line, linewidth=0.8, alpha=0.5, marker=".",
                    label=f"{dist}, {assoc}: the same on the frames' p50")
            ax.plot(xs, ys_pool, color=colour, linestyle=":", marker="x", markersize=3,
                    label=f"{dist}, {assoc}: 1 thr / 2 thr always pool")
            if assoc == "dense":
                ax.plot(xs, caps, color=colour, linestyle="-", alpha=0.25, linewidth=4,
                        label=f"{dist}: whole groups on 2 threads, cap")
    ax.axhline(1.0, color="black", linewidth=0.8)
    ax.axhline(2.0, color="gray", linewidth=0.8, linestyle="--")
    ax.set_xscale("log")
    ax.set_xlabel("objects per frame (3 classes; skewed: Zipf, 6 objects are (3,2,1); crowded: 1242x375)")
    ax.set_ylabel("speed-up, 2 threads over 1 (same run)")
    ax.set_title("Where the parallel speed-up stops")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    note_skips(ax, sel)
    save(fig, out, "bench-threads.png", written)
    md.append("\n1/2 thr: of the mean frame times (Google Benchmark's); p50: of the median frames, which a "
              "frame preempted by another process does not move. The cap: the groups' work by cort-bench's cost model (0.5 µs per object + 0.0165 µs per "
              "track-detection pair of a class), total over the best split of whole groups onto 2 threads.\n")


def sparse_section(runs, out, written, md):
    sel = [r for r in runs if r["sweep"] in ("objects", "classes")]
    pairs = []
    for r in sel:
        if r.get("assoc") != "dense" or r["skipped"]:
            continue
        for assoc in ("sparse", "sparse-gated"):
            other = one(sel, sweep=r["sweep"], geometry=r["geometry"], n=r["n"], classes=r["classes"],
                        dist=r["dist"], threads=r["threads"], assoc=assoc)
            if other:
                pairs.append((r, other, assoc))
    fig, ax = plt.subplots(figsize=(8, 5))
    if pairs:
        for sweep, geometry, dist, assoc, colour in (("objects", "spread", "balanced", "sparse", "tab:blue"),
                                                     ("objects", "crowded", "balanced", "sparse", "navy"),
                                                     ("objects", "spread", "balanced", "sparse-gated", "tab:green"),
                                                     ("objects", "crowded", "balanced", "sparse-gated", "darkgreen")):
            for threads, line in (("1", "-"), ("2", "--")):
                sel_pairs = sorted((p for p in pairs if p[0]["sweep"] == sweep and p[0]["geometry"] == geometry
                                    and p[0]["threads"] == threads and p[2] == assoc), key=lambda p: p[0]["n"])
                if sel_pairs:
                    ax.plot([p[0]["n"] for p in sel_pairs], [p[0]["real_us"] / p[1]["real_us"] for p in sel_pairs],
                            color=colour, linestyle=line, marker="o", markersize=3,
                            label=f"{geometry}, {assoc}, {threads} thr")
        ax.axhline(1.0, color="black", linewidth=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.legend(fontsize=7)
    else:
        note = skip_note(sel, "sparse") or "no sparse variants in this run"
        ax.text(0.5, 0.5, "No sparse association measured:\n" + note[:90] + "\n" + note[90:180],
                ha="center", va="center", transform=ax.transAxes, fontsize=9)
    ax.set_xlabel("objects per frame (20 balanced classes)")
    ax.set_ylabel("dense time / sparse time (same run)")
    ax.set_title("Dense vs sparse association")
    ax.grid(True, which="both", alpha=0.3)
    save(fig, out, "bench-sparse.png", written)


def paper_section(benchmarks, out, written, md):
    frame, classes = {}, {}
    names = {}
    for b in benchmarks:
        if skipped(b):
            continue
        name = b["name"]
        if name.startswith("BM_TrackerFrame/scenario:"):
            parts = dict(p.split(":", 1) for p in name.split("/")[1:] if ":" in p)
            label = b.get("label", "")
            scenario = label.split(" ")[0] if label else parts["scenario"]
            names[int(parts["scenario"])] = scenario
            frame[(scenario, PAPER_MODES[int(parts["mode"])])] = b
        elif name.startswith("BM_PaperClasses/scenario:"):
            scenario = b.get("label") or name.split(":")[1]
            names[int(name.split(":")[1].split("/")[0])] = scenario
            classes[scenario] = b
    if not classes and not frame:
        return
    order = [names[k] for k in sorted(names)]

    md.append("## The paper's scenarios (Table I) beside ours\n")
    md.append("The paper: milliseconds, mean of 50 executions on an i7, filling the cost matrices and "
              "solving. Ours: microseconds, mean ± sd over frames of stage 1 + stage 2 (the same work) of "
              "each class's solver alone (BM_PaperClasses), the largest class, the 2-thread tracker's "
              "per-group phase (wall), and the monolithic baseline's stage 1 + stage 2 (BM_TrackerFrame).\n")
    md.append("| scenario | paper car | paper bus | paper motorbike | paper CORT | paper DeepSORT | paper ratio | "
              "car | bus | motorbike | largest class | CORT 2 thr wall | monolithic | ratio (largest) | "
              "ratio (2 thr wall) |")
    md.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    rows = []
    for s in order:
        p = PAPER_TABLE.get(s)
        c = classes.get(s, {})
        mono = frame.get((s, "monolithic"), {})
        two = frame.get((s, "cort-2threads"), {})
        ours = [c.get(f"{k}_match_us") for k in PAPER_CLASSES]
        sds = [c.get(f"{k}_match_sd_us") for k in PAPER_CLASSES]
        largest = c.get("max_class_match_us")
        wall = two.get("match_wall_us")
        mono_match, mono_sd = mono.get("match_us"), mono.get("match_sd_us")
        paper_cells = (["–"] * 6 if p is None else
                       [f"{p[0]:.2f} ± {p[1]:.2f}", f"{p[2]:.2f} ± {p[3]:.2f}", f"{p[4]:.2f} ± {p[5]:.2f}",
                        f"{p[6]:.2f}", f"{p[7]:.2f} ± {p[8]:.2f}", f"{p[7] / p[6]:.1f}"])
        our_cells = [f"{fmt(m, 2)} ± {fmt(d, 2)}" if m else "0" for m, d in zip(ours, sds)]
        our_cells += [fmt(largest, 2), fmt(wall, 2),
                      f"{fmt(mono_match, 2)} ± {fmt(mono_sd, 2)}" if mono_match else "–",
                      fmt(ratio(mono_match, largest), 1), fmt(ratio(mono_match, wall), 1)]
        md.append(f"| {s} | " + " | ".join(paper_cells + our_cells) + " |")
        rows.append((s, p, largest, wall, mono_match))
    md.append("")
    md.append("Whole frames (BM_TrackerFrame, Tracker::step per frame, µs, mean ± sd over frames):\n")
    md.append("| scenario | " + " | ".join(PAPER_MODES) + " | monolithic / cort-1thread | cort-1thread / cort-2threads |")
    md.append("|---|" + "---:|" * (len(PAPER_MODES) + 2))
    for s in order:
        cells = []
        for m in PAPER_MODES:
            b = frame.get((s, m))
            cells.append(f"{fmt(to_us(b['real_time'], b['time_unit']), 2)} ± {fmt(b.get('step_sd_us'), 2)}"
                         if b else "–")
        c1, c2, mono = (frame.get((s, m)) for m in ("cort-1thread", "cort-2threads", "monolithic"))
        t = [to_us(b["real_time"], b["time_unit"]) if b else None for b in (c1, c2, mono)]
        cells += [fmt(ratio(t[2], t[0]), 2), fmt(ratio(t[0], t[1]), 2)]
        md.append(f"| {s} | " + " | ".join(cells) + " |")
    md.append("")

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    xs = range(len(rows))
    labels = [r[0] for r in rows]
    paper_rows = [r for r in rows if r[1]]
    px = [labels.index(r[0]) for r in paper_rows]
    ax1.bar([x - 0.2 for x in px], [r[1][6] for r in paper_rows], width=0.4, color="tab:blue", label="CORT")
    ax1.bar([x + 0.2 for x in px], [r[1][7] for r in paper_rows], width=0.4, color="tab:gray",
            yerr=[r[1][8] for r in paper_rows], capsize=2, label="DeepSORT (monolithic)")
    ax1.set_xticks(px)
    ax1.set_xticklabels([r[0] for r in paper_rows], rotation=45, fontsize=7)
    ax1.set_ylabel("match time (ms)")
    ax1.set_title("The paper (Table I, i7 CPU)")
    ax1.legend(fontsize=7)
    ax2.bar([x - 0.27 for x in xs], [r[2] or 0 for r in rows], width=0.27, color="tab:blue",
            label="largest class (stage 1 + 2)")
    ax2.bar(list(xs), [r[3] or 0 for r in rows], width=0.27, color="tab:cyan", label="CORT 2 threads, wall")
    ax2.bar([x + 0.27 for x in xs], [r[4] or 0 for r in rows], width=0.27, color="tab:gray",
            label="monolithic (stage 1 + 2)")
    ax2.set_yscale("log")
    ax2.set_xticks(list(xs))
    ax2.set_xticklabels(labels, rotation=45, fontsize=7)
    ax2.set_ylabel("match time (µs)")
    ax2.set_title("Ours (C++ -O3, this machine)")
    ax2.legend(fontsize=7)
    save(fig, out, "bench-paper.png", written)


BEGIN_MARK = "<!-- bench-tables: begin (tools/bench-sweeps.sh --docs writes this part) -->"
END_MARK = "<!-- bench-tables: end -->"


def update_doc(path, tables):
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        sys.exit(f"plot-bench: error: {path}: {e}")
    begin, end = text.find(BEGIN_MARK), text.find(END_MARK)
    if begin < 0 or end < begin:
        sys.exit(f"plot-bench: error: {path}: no '{BEGIN_MARK}' line followed by '{END_MARK}'")
    body = tables.split("\n", 1)[1].lstrip("\n")  # without tables.md's title
    # One heading level down: the part sits under a heading of the page.
    body = "\n".join("#" + line if line.startswith("##") else line for line in body.split("\n"))
    text = text[:begin + len(BEGIN_MARK)] + "\n\n" + body.rstrip("\n") + "\n\n" + text[end:]
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("json", help="cort-bench --benchmark_out file")
    parser.add_argument("--out", required=True, help="directory for the PNGs and tables.md")
    parser.add_argument("--update-doc", metavar="FILE", help="put tables.md into FILE between the bench-tables marks")
    args = parser.parse_args()
    data = load(args.json)
    benchmarks = results(data["benchmarks"])
    os.makedirs(args.out, exist_ok=True)
    runs = sweep_runs(benchmarks)
    written, md = [], []
    ctx = data.get("context", {})
    md.append(f"# cort-bench results\n\nRun: {ctx.get('cort_version', '?')}, {ctx.get('date', '?')}, "
              f"{ctx.get('num_cpus', '?')} CPUs, load average "
              f"{', '.join(f'{x:.2f}' for x in ctx.get('load_avg', []))}, "
              f"quick: {ctx.get('cort_bench_quick', '?')}, motion gate: {ctx.get('cort_motion_gate', '?')}.\n")
    load_avg, cpus = ctx.get("load_avg") or [0.0], ctx.get("num_cpus") or 1
    if load_avg[0] > cpus:
        md.append(f"**Not for quoting: load average {load_avg[0]:.1f} on {cpus} CPUs at the start of this run.** Other "
                  "processes held the cores, which shows in every 2-thread ratio (and in the standard deviations); "
                  "run `tools/bench-sweeps.sh --docs` again on a quiet machine.\n")
    paper_section(benchmarks, args.out, written, md)
    objects_section(runs, args.out, written, md)
    classes_section(runs, args.out, written, md)
    threads_section(runs, args.out, written, md)
    if runs:
        sparse_section(runs, args.out, written, md)
    if not written:
        sys.exit(f"plot-bench: error: {args.json}: no cort-bench tracker results (BM_Sweep, BM_TrackerFrame, "
                 "BM_PaperClasses)")
    tables = os.path.join(args.out, "tables.md")
    with open(tables, "w", encoding="utf-8") as f:
        f.write("\n".join(md) + "\n")
    if args.update_doc:
        written.append(update_doc(args.update_doc, "\n".join(md) + "\n"))
    for path in written + [tables]:
        print(path)


if __name__ == "__main__":
    main()
