#!/usr/bin/env python3
"""Landmarks on TOSCA non-isometric pairs (gorilla -> man / woman) through
the default `adjmap match` pipeline, via the Python package (issue #17 item 5).

For each listed pair of `test_pairs_in_this_split.txt` (source = gorilla),
matches without landmarks and with L landmark pairs taken from the ground
truth (farthest-point samples of the source's ground-truth points, the
first at the highest point along y: head, hands, feet; so the choice
depends on the shapes' orientation, not only on their geometry): the
default (with the
automatic landmark restart, `landmark_restart="auto"`), without the
restart (`"never"`, at k_final 100 and 60) and always restarting, and
scores every map by exact geodesics on all ground-truth points (900 per
TOSCA shape). Training part: gorilla_01 (where the options were looked
at); held-out: gorilla_02, gorilla_03.

    pip install ./python
    python xtask/scripts/landmarks/tosca_noniso.py --data ../shared/data/TOSCA_nonIso_r \
        --per-source 6 --out docs/reports/landmarks/tosca_noniso.json

`--pairs FILE --split train|held-out` runs another dataset of the same
layout (`vtx_5k/*.off`, `vtx_5k/corres/*.vts`), e.g. near-isometric
FAUST_r pairs: `--data ../shared/data/FAUST_r --pairs
docs/splits/faust_r-train.txt --split train`.
"""

import argparse
import datetime
import json
import os
import subprocess
import sys
import time
import warnings

import numpy as np

import adjmap


def fps_landmarks(src, vs, vt, n):
    p = src.vertices[vs]
    idx = [int(np.argmax(p[:, 1]))]
    d = np.linalg.norm(p - p[idx[0]], axis=1)
    for _ in range(n - 1):
        i = int(np.argmax(d))
        idx.append(i)
        d = np.minimum(d, np.linalg.norm(p - p[i], axis=1))
    return np.stack([vs, vt], axis=1)[idx]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", required=True)
    ap.add_argument("--per-source", type=int, default=6, help="pairs per gorilla (listed order)")
    ap.add_argument("--landmarks", type=int, default=5)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--pairs", default=None,
                    help="pair list (default: DATA/test_pairs_in_this_split.txt)")
    ap.add_argument("--split", choices=["auto", "train", "held-out"], default="auto",
                    help="label of every pair; auto: train if the source ends in _01")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    warnings.simplefilter("ignore", RuntimeWarning)
    shapes = os.path.join(a.data, "vtx_5k")
    vts = lambda n: np.loadtxt(os.path.join(shapes, "corres", n + ".vts"), dtype=np.int64) - 1
    pair_file = a.pairs or os.path.join(a.data, "test_pairs_in_this_split.txt")
    pairs = [l.split() for l in open(pair_file) if l.strip()]
    by_src = {}
    for s, t in pairs:
        by_src.setdefault(s, []).append(t)
    configs = [
        ("none", dict(), False),
        ("landmarks_no_restart", dict(landmark_restart="never"), True),
        ("landmarks_kfinal60_no_restart", dict(k_final=60, landmark_restart="never"), True),
        ("landmarks", dict(), True),
        ("landmarks_always_restart", dict(landmark_restart="always"), True),
    ]
    rows = []
    t0 = time.time()
    for s in sorted(by_src):
        src = adjmap.read_mesh(os.path.join(shapes, s + ".off"))
        bs = src.basis(100, threads=a.threads)
        for t in by_src[s][: a.per_source]:
            tgt = adjmap.read_mesh(os.path.join(shapes, t + ".off"))
            bt = tgt.basis(100, threads=a.threads)
            vs, vt = vts(s), vts(t)
            gt = np.stack([vs, vt], axis=1)
            lm = fps_landmarks(src, vs, vt, a.landmarks)
            split = a.split if a.split != "auto" else ("train" if s.endswith("_01") else "held-out")
            row = {"src": s, "tgt": t, "split": split}
            for name, kw, use in configs:
                r = adjmap.match(src, tgt, landmarks=lm if use else None, basis_src=bs,
                                 basis_tgt=bt, threads=a.threads, **kw)
                e = adjmap.evaluate(r.p2p, src, tgt, gt=gt, samples=0, threads=a.threads)
                row[name] = e["mean_geodesic_error"]
                if name == "landmarks":
                    row["landmark_restart"] = r.landmark_restart
            rows.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    summary = {}
    for split in ("train", "held-out"):
        sel = [r for r in rows if r["split"] == split]
        summary[split] = {
            name: {
                "pairs": len(sel),
                "mean": float(np.mean([r[name] for r in sel])),
                "above_0.1": int(sum(r[name] > 0.1 for r in sel)),
                "worst": float(max(r[name] for r in sel)),
            }
            for name, _, _ in configs
        } if sel else {}
        if sel:
            summary[split]["restarts_applied"] = sum(
                bool(r["landmark_restart"] and r["landmark_restart"]["applied"]) for r in sel)
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True).stdout.strip()
    except OSError:
        commit = "unknown"
    report = {
        "provenance": {
            "command": " ".join(sys.argv),
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
            "commit": commit,
            "load": os.getloadavg()[0],
            "seconds": time.time() - t0,
            "landmarks": a.landmarks,
        },
        "summary": summary,
        "pairs": rows,
    }
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(report, f, indent=1)
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
