#!/usr/bin/env python3
"""Collect compare.sh's outputs into OUT/compare.json and OUT/compare.md (standard library only).

Per tool (ours_<method>, pyfm, pyfm_orient): mean / median / max of the per-pair mean geodesic
error (adjmap eval, exact geodesics, divided by sqrt(area(TGT))), pairs above 0.06, flips
(fmap_core::eval::is_flipped rule on the two evaluations: mean_direct > 0.1 and
mean_sym < 0.5 * mean_direct; FAUST only), and mean seconds per stage (wall; pyFM also
process CPU per stage; ours whole-command wall and CPU from /usr/bin/time).
Cost: O(pairs x tools) small JSON reads.
"""

import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys


def provenance():
    """Where the numbers come from: date, commit, threads, the command."""
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True
        ).stdout.strip()
    except OSError:
        commit = "unknown"
    return {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
        "commit": commit,
        "threads": int(os.environ.get("THREADS", "1")),
        "command": os.environ.get("COMPARE_COMMAND", ""),
    }

FLIP_RATIO = 0.5  # fmap_core::eval::symmetry::FLIP_RATIO
FLIP_MIN_DIRECT_ERROR = 0.1  # fmap_core::eval::symmetry::FLIP_MIN_DIRECT_ERROR


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def main(argv):
    p = argparse.ArgumentParser()
    p.add_argument("--out", required=True)
    p.add_argument("--kind", required=True)
    p.add_argument("--samples", type=int, required=True)
    p.add_argument("--methods", required=True)
    a = p.parse_args(argv)
    out = a.out
    methods = a.methods.split()

    pairs = []
    with open(os.path.join(out, "pairs.tsv")) as f:
        for line in f:
            parts = line.rstrip("\n").split("\t")
            if len(parts) >= 3:
                pairs.append(parts[0])

    pyfm = load(os.path.join(out, "pyfm", "pyfm_timings.json")) or {"pairs": []}
    pyfm_by_name = {e["name"]: e for e in pyfm.get("pairs", [])}

    rows = {}  # tool -> list of per-pair dicts

    def add(tool, rec):
        rows.setdefault(tool, []).append(rec)

    for name in pairs:
        for m in methods:
            d = os.path.join(out, "ours", m, name)
            summ = load(os.path.join(d, "summary.json"))
            ev = load(os.path.join(out, "eval", f"{name}__ours_{m}.json"))
            evs = load(os.path.join(out, "eval", f"{name}__ours_{m}.sym.json"))
            if summ is None or ev is None:
                continue
            stages = dict(summ.get("stage_seconds", {}))
            init = (summ.get("init") or {}).get("stage_seconds") or {}
            for k, v in init.items():
                stages[f"pipeline.{k}"] = v
            wall = cpu = None
            try:  # /usr/bin/time -f '%e %U %S'
                with open(os.path.join(d, "time.txt")) as f:
                    w, u, sy = (float(x) for x in f.read().split()[-3:])
                wall, cpu = w, u + sy
            except (OSError, ValueError):
                try:  # older runs: wall only
                    with open(os.path.join(d, "wall_seconds")) as f:
                        wall = float(f.read())
                except (OSError, ValueError):
                    pass
            add(
                f"ours_{m}",
                {
                    "pair": name,
                    "error": ev["mean_geodesic_error"],
                    "sym_error": evs["mean_geodesic_error"] if evs else None,
                    "auc": ev.get("auc"),
                    "stages": stages,
                    "tool_seconds": summ.get("seconds"),
                    "wall_seconds": wall,
                    "cpu_seconds": cpu,
                },
            )
        e = pyfm_by_name.get(name)
        if e is None:
            continue
        for v, ve in e["variants"].items():
            ev = load(os.path.join(out, "eval", f"{name}__{v}.json"))
            evs = load(os.path.join(out, "eval", f"{name}__{v}.sym.json"))
            if ev is None:
                continue
            stages = dict(e["stage_seconds"])
            stages.update(ve["stage_seconds"])
            cpu_stages = dict(e.get("stage_cpu_seconds") or {})
            cpu_stages.update(ve.get("stage_cpu_seconds") or {})
            add(
                v,
                {
                    "pair": name,
                    "error": ev["mean_geodesic_error"],
                    "sym_error": evs["mean_geodesic_error"] if evs else None,
                    "auc": ev.get("auc"),
                    "stages": stages,
                    # shared per-pair stages (load, basis, descriptors) + this variant's stages
                    "tool_seconds": sum(stages.values()),
                    "wall_seconds": None,
                    "cpu_seconds": sum(cpu_stages.values()) if cpu_stages else None,
                    "cpu_stages": cpu_stages,
                },
            )

    summary = {}
    for tool, recs in rows.items():
        errs = [r["error"] for r in recs]
        flips = [
            r["pair"]
            for r in recs
            if r["sym_error"] is not None
            and r["error"] > FLIP_MIN_DIRECT_ERROR
            and r["sym_error"] < FLIP_RATIO * r["error"]
        ]
        stage_keys = sorted({k for r in recs for k in r["stages"]})
        summary[tool] = {
            "n_pairs": len(recs),
            "mean_error": mean(errs),
            "median_error": statistics.median(errs) if errs else None,
            "max_error": max(errs) if errs else None,
            "pairs_above_0.06": sum(1 for x in errs if x > 0.06),
            "mean_auc": mean([r["auc"] for r in recs]),
            # FAUST: maps with direct error <= 0.1 cannot be flipped by the rule (no sym eval run)
            "flips": len(flips) if a.kind == "faust" else None,
            "flipped_pairs": flips,
            "mean_stage_seconds": {k: mean([r["stages"].get(k) for r in recs]) for k in stage_keys},
            "mean_tool_seconds": mean([r["tool_seconds"] for r in recs]),
            "mean_wall_seconds": mean([r["wall_seconds"] for r in recs]),
            "mean_cpu_seconds": mean([r["cpu_seconds"] for r in recs]),
            "mean_stage_cpu_seconds": {
                k: mean([(r.get("cpu_stages") or {}).get(k) for r in recs])
                for k in sorted({k for r in recs for k in (r.get("cpu_stages") or {})})
            },
            "per_pair": recs,
        }

    uptime = []
    try:
        with open(os.path.join(out, "uptime.log")) as f:
            uptime = [line.strip() for line in f]
    except OSError:
        pass
    result = {
        "kind": a.kind,
        "samples": a.samples,
        "pairs": pairs,
        "pyfm_version": pyfm.get("pyfm_version"),
        "pyfm_settings": pyfm.get("settings"),
        "pyfm_threads": pyfm.get("threads"),
        "tools": summary,
        "uptime": uptime,
    }
    result["provenance"] = provenance()
    with open(os.path.join(out, "compare.json"), "w") as f:
        json.dump(result, f, indent=1)

    def fmt(x, nd=4):
        return "–" if x is None else f"{x:.{nd}f}"

    lines = [
        (
            f"# pyFM vs adjmap — {a.kind}, {len(pairs)} pairs, errors by `adjmap eval` "
            f"(exact geodesics, {a.samples or 'all'} samples)"
        ),
        "",
        (
            "| tool | pairs | mean err | median | max | > 0.06 | flips | s/pair (stages, wall) "
            "| s/pair (command wall) | s/pair (CPU) |"
        ),
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for tool, s in summary.items():
        lines.append(
            f"| {tool} | {s['n_pairs']} | {fmt(s['mean_error'])} | {fmt(s['median_error'])} | "
            f"{fmt(s['max_error'])} | {s['pairs_above_0.06']} | "
            f"{'–' if s['flips'] is None else s['flips']} | {fmt(s['mean_tool_seconds'], 2)} | "
            f"{fmt(s['mean_wall_seconds'], 2)} | {fmt(s['mean_cpu_seconds'], 2)} |"
        )
    lines += ["", "Mean seconds per stage (wall; CPU where recorded):", ""]
    for tool, s in summary.items():
        st = ", ".join(f"{k} {v:.2f}" for k, v in s["mean_stage_seconds"].items() if v is not None)
        lines.append(f"- **{tool}**: {st}")
        if s["mean_stage_cpu_seconds"]:
            cs = ", ".join(f"{k} {v:.2f}" for k, v in s["mean_stage_cpu_seconds"].items() if v is not None)
            lines.append(f"  - CPU: {cs}")
    if any(s["flipped_pairs"] for s in summary.values()):
        lines += ["", "Flipped pairs:", ""]
        for tool, s in summary.items():
            if s["flipped_pairs"]:
                lines.append(f"- {tool}: {', '.join(s['flipped_pairs'])}")
    lines += ["", "Load (`uptime`) during the run:", ""] + [f"    {u}" for u in uptime]
    with open(os.path.join(out, "compare.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
