#!/usr/bin/python3
"""Plots and the Markdown report of build/bench/evaluate's CSV files.

    evaluation_report.py DATA_DIR MARKDOWN IMAGE_DIR COMMAND

Reads lod.csv, rate.csv, decode.csv, scaling.csv, inputs.csv and about.txt
from DATA_DIR; writes the PNG plots to IMAGE_DIR and the report to MARKDOWN
(image links relative to it). Exits 1 naming what is missing or malformed.
"""
import csv
import math
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PSNR_TARGETS = [55, 60, 65, 70, 75, 80, 85, 90]


def fail(why):
    print("evaluation_report: " + why, file=sys.stderr)
    sys.exit(1)


def read(data, name, columns):
    path = os.path.join(data, name)
    if not os.path.isfile(path):
        fail(f"{path} is missing")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(f"{path} has no rows")
    missing = [c for c in columns if c not in rows[0]]
    if missing:
        fail(f"{path} lacks the columns {', '.join(missing)}")
    for r in rows:
        for c in columns:
            if r[c] in ("", None):
                fail(f"{path}: empty {c} in a row of {r.get('mesh', r.get('source', '?'))}")
    return rows


def num(x):
    return float(x)


def fmt_ratio(x):
    if x is not None and math.isinf(x):
        return "inf"  # the peer is exact there
    return "n/a" if x is None or not math.isfinite(x) else f"{x:.2f}"


def interpolate_bytes(curve, target):
    """Bytes at `target` dB on a (psnr, bytes) curve, log-linear between
    the points around it; None outside the measured range."""
    pts = sorted(curve)
    for (p0, b0), (p1, b1) in zip(pts, pts[1:]):
        if p0 <= target <= p1 and p1 > p0:
            w = (target - p0) / (p1 - p0)
            return math.exp(math.log(b0) * (1 - w) + math.log(b1) * w)
    return None


def lower_envelope(curves):
    """Per PSNR target, the fewest bytes over several curves."""
    out = {}
    for t in PSNR_TARGETS:
        best = [b for b in (interpolate_bytes(c, t) for c in curves) if b is not None]
        out[t] = min(best) if best else None
    return out


def median(v):
    v = sorted(x for x in v if not math.isnan(x))
    return v[len(v) // 2] if v else float("nan")


def fit_exponent(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    sxy = sum((p[0] - mx) * (p[1] - my) for p in pts)
    return sxy / sxx if sxx > 0 else float("nan")


def check_plausible(inputs, lod, rate, scaling):
    """What every run must show, whatever the machine: finer levels are
    closer to the input and cost more bytes, meshoptimizer stays within its
    triangle budget, more Draco bits give a higher PSNR, and the scaling
    sizes grow by four."""
    for m in inputs:
        levels = sorted((int(r["parameter"]), num(r["rms"])) for r in lod if r["mesh"] == m and r["method"] == "scm-uniform")
        if len(levels) < 2 or any(b[1] >= a[1] for a, b in zip(levels, levels[1:])):
            fail(f"{m}: the uniform levels do not get closer to the input level by level: {levels}")
        for r in lod:
            if r["mesh"] == m and r["method"] == "meshopt" and num(r["triangles"]) > num(r["parameter"]):
                fail(f"{m}: meshoptimizer returned {r['triangles']} triangles for a budget of {r['parameter']}")
        for codec, bits in {(r["codec"], r["bits"]) for r in rate if r["mesh"] == m and r["codec"] != "draco"}:
            rows = sorted((int(r["level"]), num(r["bytes"]), num(r["psnr"])) for r in rate
                          if r["mesh"] == m and r["codec"] == codec and r["bits"] == bits)
            if any(b[1] <= a[1] for a, b in zip(rows, rows[1:])):
                fail(f"{m}: the .scm prefix does not grow level by level ({codec} {bits})")
            if any(b[2] < a[2] - 0.5 for a, b in zip(rows, rows[1:])):
                fail(f"{m}: the PSNR of the .scm falls from one level to the next ({codec} {bits})")
        draco = sorted((int(r["bits"]), num(r["psnr"])) for r in rate if r["mesh"] == m and r["codec"] == "draco")
        if not draco or any(b[1] < a[1] - 0.5 for a, b in zip(draco, draco[1:])):
            fail(f"{m}: Draco's PSNR does not rise with its bits: {draco}")
    sizes = [num(r["triangles"]) for r in scaling]
    if any(b != 4 * a for a, b in zip(sizes, sizes[1:])):
        fail(f"the scaling sizes are not four times apart: {sizes}")


def finish_panel(ax, title, xlabel, ylabel):
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)


def save(fig, axes, images, name, written, legend_size):
    axes[0].legend(fontsize=legend_size)
    fig.tight_layout()
    fig.savefig(os.path.join(images, name), dpi=80)
    plt.close(fig)
    written.append(name)


def grid(n):
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.8 * rows), squeeze=False)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    return fig, [axes[k // cols][k % cols] for k in range(n)]


def main():
    if len(sys.argv) != 5:
        fail("usage: evaluation_report.py DATA_DIR MARKDOWN IMAGE_DIR COMMAND")
    data, markdown, images, command = sys.argv[1:]
    os.makedirs(images, exist_ok=True)
    inputs = {r["mesh"]: r for r in read(data, "inputs.csv", ["mesh", "triangles", "vertices", "diagonal"])}
    lod = read(data, "lod.csv", ["mesh", "method", "parameter", "triangles", "hausdorff", "rms"])
    rate = read(data, "rate.csv", ["mesh", "codec", "bits", "level", "triangles", "bytes", "psnr"])
    decode = read(data, "decode.csv", ["mesh", "scm_seconds", "draco_cli_seconds", "triangles"])
    scaling = read(data, "scaling.csv", ["triangles", "parametrize_s", "base_mesh_s", "refine_s", "encode_s",
                                         "decode_s", "refine_mb", "decode_mb"])
    check_plausible(inputs, lod, rate, scaling)
    about_path = os.path.join(data, "about.txt")
    about = open(about_path).read().strip() if os.path.isfile(about_path) else ""
    meshes = list(inputs)
    rel = os.path.relpath(images, os.path.dirname(os.path.abspath(markdown)))
    written = []

    # Error against triangle count.
    fig, axes = grid(len(meshes))
    styles = {"scm-uniform": ("o-", "ours, uniform levels"), "scm-adaptive": ("s-", "ours, adaptive"),
              "scm-budget-fit": ("D-", "ours, --triangles N --fit"), "meshopt": ("^-", "meshoptimizer"),
              "gltfpack": ("v:", "gltfpack -si")}
    for ax, m in zip(axes, meshes):
        for method, (style, label) in styles.items():
            rows = sorted((num(r["triangles"]), num(r["rms"]) * 100) for r in lod
                          if r["mesh"] == m and r["method"] == method)
            if rows:
                ax.loglog([r[0] for r in rows], [r[1] for r in rows], style, label=label, ms=4)
        finish_panel(ax, m, "triangles", "symmetric RMS, % of diagonal")
    save(fig, axes, images, "eval_lod.png", written, 8)

    # Bytes against PSNR.
    fig, axes = grid(len(meshes))
    for ax, m in zip(axes, meshes):
        for bits in sorted({r["bits"] for r in rate if r["mesh"] == m and r["codec"] == "scm"}, key=int):
            rows = sorted((num(r["bytes"]), num(r["psnr"])) for r in rate
                          if r["mesh"] == m and r["codec"] == "scm" and r["bits"] == bits)
            ax.semilogx([r[0] for r in rows], [r[1] for r in rows], "o-", ms=3, label=f".scm {bits} bits, by level")
        for fraction in sorted({r["bits"] for r in rate if r["mesh"] == m and r["codec"] == "scm-steps"}, key=float):
            rows = sorted((num(r["bytes"]), num(r["psnr"])) for r in rate
                          if r["mesh"] == m and r["codec"] == "scm-steps" and r["bits"] == fraction)
            ax.semilogx([r[0] for r in rows], [r[1] for r in rows], "s:", ms=3,
                        label=f".scm, step per level {fraction} x its RMS")
        rows = sorted((num(r["bytes"]), num(r["psnr"])) for r in rate if r["mesh"] == m and r["codec"] == "draco")
        if rows:
            ax.semilogx([r[0] for r in rows], [r[1] for r in rows], "k^--", ms=4, label="Draco -qp 6-16, original")
        finish_panel(ax, m, "bytes", "PSNR, dB")
    save(fig, axes, images, "eval_rate.png", written, 7)

    # Time and memory against input size.
    sizes = [num(r["triangles"]) for r in scaling]
    stages = ["parametrize_s", "base_mesh_s", "refine_s", "encode_s", "decode_s"]
    remesh_s = [num(r["parametrize_s"]) + num(r["base_mesh_s"]) + num(r["refine_s"]) for r in scaling]
    peak = [max(num(r[c]) for c in r if c.endswith("_mb")) for r in scaling]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8))
    for st in stages:
        a1.loglog(sizes, [max(num(r[st]), 1e-6) for r in scaling], "o-", ms=4, label=st[:-2].replace("_", " "))
    a1.set_xlabel("input triangles")
    a1.set_ylabel("seconds")
    a1.legend(fontsize=8)
    a1.grid(True, which="both", alpha=0.3)
    a2.loglog(sizes, peak, "o-")
    a2.set_xlabel("input triangles")
    a2.set_ylabel("peak resident MB")
    a2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(images, "eval_scaling.png"), dpi=80)
    plt.close(fig)
    written.append("eval_scaling.png")

    for w in written:
        p = os.path.join(images, w)
        if not os.path.isfile(p) or os.path.getsize(p) < 1000:
            fail(f"{p} was not written")

    out = []
    out.append("# Evaluation against meshoptimizer and Draco\n")
    out.append(f"Written by `{command}` on {time.strftime('%Y-%m-%d')}; {about.replace(chr(10), '; ')}. "
               "Every figure below comes from that run: distances are symmetric (Hausdorff over area-uniform "
               "samples plus vertices, both ways; mean and RMS over the samples alone), relative to the input's bounding-box diagonal; times are medians of "
               "interleaved runs on a shared machine, so quote ratios.\n")
    out.append("Inputs: " + ", ".join(f"{m} ({int(num(inputs[m]['triangles'])):,} triangles)" for m in meshes) + ".\n")

    out.append("## LODs for engines: a triangle budget, fitted\n")
    out.append("`scm-remesh --triangles N --fit` at N = 1/4, 1/8 and 1/16 of the input's triangles: adaptive "
               "refinement to the budget (worst first by the symmetric distance, from a base mesh of N/32 "
               "triangles), then every vertex placed by least squares against the input (`--fit`). Against "
               "`meshopt_simplify` at the same triangle count; ratios are ours over meshoptimizer's, below 1 we "
               "are closer. The bar: RMS at most 1.5, Hausdorff at most 1. In brackets, the same remesh before "
               "the fit (its vertices on the input). The last column: ours over `gltfpack -si 1/k -noq` (the same "
               "simplifier as a user calls it on a GLB of the input, its triangle count in brackets).\n")
    out.append("| mesh | N | ours | RMS % | RMS ratio | Hausdorff % | Hausdorff ratio | bar met | "
               "vs gltfpack -si 1/k: RMS, Hausdorff |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    budget_rms, budget_h, met, meshes_met = [], [], 0, {}
    for m in meshes:
        mo = {r["parameter"]: r for r in lod if r["mesh"] == m and r["method"] == "meshopt"}
        plain = {r["parameter"]: r for r in lod if r["mesh"] == m and r["method"] == "scm-budget"}
        packed = {r["parameter"]: r for r in lod if r["mesh"] == m and r["method"] == "gltfpack"}
        for r in lod:
            if r["mesh"] != m or r["method"] != "scm-budget-fit":
                continue
            peer = mo.get(r["triangles"])
            if peer is None:
                continue
            ratio = lambda a, key: num(a[key]) / num(peer[key]) if num(peer[key]) > 0 else float("inf")
            rr, rh = ratio(r, "rms"), ratio(r, "hausdorff")
            p = plain.get(r["parameter"])
            before = f" ({fmt_ratio(ratio(p, 'rms'))})" if p else ""
            before_h = f" ({fmt_ratio(ratio(p, 'hausdorff'))})" if p else ""
            ok = rr <= 1.5 and rh <= 1.0
            met += ok
            meshes_met.setdefault(m, []).append(rr <= 1.5)
            budget_rms.append(rr)
            budget_h.append(rh)
            g = packed.get(r["parameter"])
            vs_g = (f"{fmt_ratio(num(r['rms']) / num(g['rms']) if num(g['rms']) > 0 else float('inf'))}, "
                    f"{fmt_ratio(num(r['hausdorff']) / num(g['hausdorff']) if num(g['hausdorff']) > 0 else float('inf'))}"
                    f" ({int(num(g['triangles'])):,})") if g else "n/a"
            out.append(f"| {m} | {int(num(r['parameter'])):,} | {int(num(r['triangles'])):,} | "
                       f"{num(r['rms']) * 100:.3f} | {fmt_ratio(rr)}{before} | {num(r['hausdorff']) * 100:.3f} | "
                       f"{fmt_ratio(rh)}{before_h} | {'yes' if ok else 'no'} | {vs_g} |")
    out.append("")
    if budget_rms:
        rms_ok = sum(1 for oks in meshes_met.values() if all(oks))
        out.append(f"Median over {len(budget_rms)} budgets: RMS ratio {fmt_ratio(median(budget_rms))}, "
                   f"Hausdorff ratio {fmt_ratio(median(budget_h))}. Both bars met at {met} of "
                   f"{len(budget_rms)} budgets; the RMS bar alone on {rms_ok} of {len(meshes_met)} meshes at "
                   "every budget.\n")

    out.append("## LODs: error against triangle count\n")
    out.append("Our uniform levels, adaptive remeshes (`--max-error`) and budgets (`--triangles`), each as it "
               "is (vertices on the input) and fitted (`--fit`), against `meshopt_simplify` on the "
               "input at the same triangle count (meshoptimizer's simplifier, no border lock, target error "
               "unbounded so that the count decides). Ratios are ours over meshoptimizer's; below 1 we are "
               "closer. The columns at 1/4 to 1/16 of the input's triangles are the range a LOD chain "
               "lives in.\n")
    out.append(f"![error against triangle count]({rel}/eval_lod.png)\n")
    out.append("| mesh | ours | triangles | meshoptimizer's | fraction of input | RMS % | RMS ratio | Hausdorff % | "
               "Hausdorff ratio |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    ratios_rms, ratios_h, in_range = [], [], []
    for m in meshes:
        n_in = num(inputs[m]["triangles"])
        mo = {r["parameter"]: r for r in lod if r["mesh"] == m and r["method"] == "meshopt"}
        for r in lod:
            if r["mesh"] != m or r["method"] == "meshopt":
                continue
            t = int(num(r["triangles"]))
            peer = mo.get(str(t))
            if peer is None:
                continue
            rr = num(r["rms"]) / num(peer["rms"]) if num(peer["rms"]) > 0 else float("inf")
            rh = num(r["hausdorff"]) / num(peer["hausdorff"]) if num(peer["hausdorff"]) > 0 else float("inf")
            ratios_rms.append(rr)
            ratios_h.append(rh)
            frac = t / n_in
            if 1 / 16 <= frac <= 1 / 4:
                in_range.append((m, rr, rh))
            what = {"scm-uniform": "level ", "scm-uniform-fit": "level {}, fit",
                    "scm-adaptive": "E = ", "scm-adaptive-fit": "E = {}, fit",
                    "scm-budget": "N = {}", "scm-budget-fit": "N = {}, fit"}.get(r["method"], r["method"] + " ")
            what = what.format(r["parameter"]) if "{}" in what else what + r["parameter"]
            out.append(f"| {m} | {what} | {t:,} | {int(num(peer['triangles'])):,} | 1/{n_in / t:.1f} | "
                       f"{num(r['rms']) * 100:.3f} | {fmt_ratio(rr)} | {num(r['hausdorff']) * 100:.2f} | "
                       f"{fmt_ratio(rh)} |")
    out.append("")

    out.append(f"Median over all {len(ratios_rms)} pairs (inf where meshoptimizer is exact): RMS ratio {fmt_ratio(median(ratios_rms))}, Hausdorff ratio "
               f"{fmt_ratio(median(ratios_h))}.")
    if in_range:
        worst = {}
        for m, rr, rh in in_range:
            w = worst.setdefault(m, [0.0, 0.0])
            w[0], w[1] = max(w[0], rr), max(w[1], rh)  # inf: meshoptimizer is exact there, we are not
        out.append(" At 1/4 to 1/16 of the input's triangles, the worst pair per mesh (the bar: RMS at most 1.5, "
                   "Hausdorff at most 1): " + ", ".join(f"{m} {fmt_ratio(w[0])} / {fmt_ratio(w[1])}"
                                                         for m, w in worst.items()) + ".")
    out.append("\n")

    out.append("## Bytes against PSNR\n")
    out.append("PSNR = 20 log10(diagonal / symmetric RMS) against the input. Ours: the uniform remesh's .scm "
               "quantized to N bits (`scm-remesh --quantization-bits N`), read progressively: the bytes up to "
               "each level and that level's PSNR. Draco: `draco_encoder -qp 6..16` on the original mesh. Per "
               "PSNR, the bytes each needs (interpolated on its curve, the fewest over our bit counts); ratios "
               "are ours over Draco's, below 1 we are smaller; n/a: a curve does not reach the PSNR (ours: the "
               "finest uniform level, at most 600,000 triangles, is not that close; Draco: not even `-qp 6` is "
               "that far).\n")
    out.append(f"![bytes against PSNR]({rel}/eval_rate.png)\n")
    out.append("| mesh | " + " | ".join(f"{t} dB" for t in PSNR_TARGETS) + " |")
    out.append("|---|" + "---|" * len(PSNR_TARGETS))
    def curves(m, codec):
        return [[(num(r["psnr"]), num(r["bytes"])) for r in rate
                 if r["mesh"] == m and r["codec"] == codec and r["bits"] == bits]
                for bits in {r["bits"] for r in rate if r["mesh"] == m and r["codec"] == codec}]

    better, cells_all, wins = 0, 0, 0
    per_level_rows = []
    for m in meshes:
        one_step = lower_envelope(curves(m, "scm"))
        ours = lower_envelope(curves(m, "scm") + curves(m, "scm-steps"))
        # Draco: one curve through its bit counts (one point each).
        draco = lower_envelope([[p for c in curves(m, "draco") for p in c]])
        cells, cells_one = [], []
        for t in PSNR_TARGETS:
            o, o1, d = ours[t], one_step[t], draco[t]
            cells.append(fmt_ratio(o / d) if o is not None and d is not None else "n/a")
            cells_one.append(fmt_ratio(o1 / d) if o1 is not None and d is not None else "n/a")
            if o is not None and d is not None:
                cells_all += 1
                wins += o < d
                better += o1 is not None and o < o1 * 0.995
        out.append(f"| {m} | " + " | ".join(cells) + " |")
        per_level_rows.append(f"| {m} | " + " | ".join(cells_one) + " |")
    out.append("")
    out.append(f"Ours is the fewest bytes over every file measured: one step for all levels (10, 12, 14 bits) or a "
               f"step per level from each level's own RMS error (`--level-steps F`, "
               f"[why it rarely pays](design/quantization_steps.md), F = "
               f"{', '.join(sorted({r['bits'] for r in rate if r['codec'] == 'scm-steps'}, key=float))}). The "
               f"per-level steps are the smaller file at {better} of the {cells_all} cells both reach; we are "
               f"smaller than Draco at {wins} of them. With one step per file only:\n")
    out.append("| mesh | " + " | ".join(f"{t} dB" for t in PSNR_TARGETS) + " |")
    out.append("|---|" + "---|" * len(PSNR_TARGETS))
    out.extend(per_level_rows)
    out.append("\n")

    out.append("## Decoding speed\n")
    out.append("The 12-bit .scm of the uniform remesh: every level decoded in memory (all its chunks, then each "
               "level's mesh), against Draco decoding the finest level alone (the same mesh, `-qp 12`) with its "
               "library in this process and with `draco_decoder` (process start and file writing included).\n")
    out.append("| mesh | finest triangles | .scm bytes | .drc bytes | .scm, all levels, ms | Draco library, ms | "
               "Draco / .scm time | draco_decoder, ms |")
    out.append("|---|---|---|---|---|---|---|---|")
    for r in decode:
        s, lib = num(r["scm_seconds"]), num(r["draco_library_seconds"]) if r.get("draco_library_seconds") else float("nan")
        ratio = lib / s if math.isfinite(lib) and s > 0 else float("nan")
        out.append(f"| {r['mesh']} | {int(num(r['triangles'])):,} | {int(num(r['scm_bytes'])):,} | "
                   f"{int(num(r['drc_bytes'])):,} | {s * 1e3:.2f} | {lib * 1e3:.2f} | {fmt_ratio(ratio)} | "
                   f"{num(r['draco_cli_seconds']) * 1e3:.1f} |")
    out.append("\n")

    out.append("## Time and memory against input size\n")
    out.append(f"`{scaling[0]['source']}` split 1-to-4 (flat) to {int(sizes[-1]):,} triangles, each size remeshed "
               "as `scm-remesh` does by default (uniform, 4 levels), encoded and decoded in a process of its own. "
               "Peak memory is the process's resident peak after each stage.\n")
    out.append(f"![time and memory against input size]({rel}/eval_scaling.png)\n")
    out.append("| input triangles | parametrize s | base mesh s | refine s | encode ms | decode ms | peak MB |")
    out.append("|---|---|---|---|---|---|---|")
    for r, p in zip(scaling, peak):
        out.append(f"| {int(num(r['triangles'])):,} | {num(r['parametrize_s']):.3f} | {num(r['base_mesh_s']):.3f} | "
                   f"{num(r['refine_s']):.3f} | {num(r['encode_s']) * 1e3:.2f} | {num(r['decode_s']) * 1e3:.3f} | "
                   f"{p:.0f} |")
    out.append("")
    out.append(f"Fitted growth (least squares on log-log): remesh time ~ n^{fit_exponent(sizes, remesh_s):.2f}, "
               f"parametrization ~ n^{fit_exponent(sizes, [num(r['parametrize_s']) for r in scaling]):.2f}, "
               f"peak memory ~ n^{fit_exponent(sizes, peak):.2f}.\n")

    with open(markdown, "w") as f:
        f.write("\n".join(out))
    print(f"evaluation_report: wrote {markdown} and {len(written)} plots in {images}")


if __name__ == "__main__":
    main()
