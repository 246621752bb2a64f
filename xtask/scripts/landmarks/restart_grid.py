#!/usr/bin/env python3
"""The exploration behind `adjmap_pipeline::LANDMARK_RESTART_SIZES` (issue
#17 item 5): on TOSCA_nonIso_r pairs with 5 landmarks (chosen as in
`tosca_noniso.py`), the default map without the restart
(`landmark_restart="never"`), then ZoomOut again at every vertex from k0 to
k1 with the landmarks held, in numpy, with either embedding: `adjoint`
(rows of Phi_src C against rows of Phi_tgt, what the library's restart
uses) or `spectral` (rows of Phi_src against rows of Phi_tgt C^T). Every
map scored by exact geodesics on all ground-truth points. Run on the
training part only (gorilla_01) to choose; the held-out check is
`tosca_noniso.py`.

    pip install ./python
    python xtask/scripts/landmarks/restart_grid.py --data ../shared/data/TOSCA_nonIso_r \
        --split train --out docs/reports/landmarks/restart_grid-train.json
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tosca_noniso import fps_landmarks  # noqa: E402

GRID = [(20, 60, "spectral"), (20, 60, "adjoint"), (20, 100, "adjoint"), (30, 40, "adjoint"),
        (30, 60, "adjoint"), (40, 50, "adjoint"), (40, 60, "adjoint"), (50, 60, "adjoint"),
        (100, 100, "adjoint")]


def nearest(a, b):
    """For each row of a, the index of the nearest row of b (brute force)."""
    d = (a * a).sum(1)[:, None] - 2 * a @ b.T + (b * b).sum(1)[None, :]
    return d.argmin(1)


def restart(p2p, bs, bt, k0, k1, lm, embedding):
    """ZoomOut at every vertex from the k0 pull-back of p2p (SRC -> TGT) to k1."""
    ps, pt, ms = bs.evecs, bt.evecs, bs.mass
    for k in range(k0, k1 + 1):
        c = (ps[:, :k] * ms[:, None]).T @ pt[p2p, :k]  # C_{X,Y}, k x k (X = TGT)
        if embedding == "adjoint":
            p2p = nearest(ps[:, :k] @ c, pt[:, :k])
        else:
            p2p = nearest(ps[:, :k], pt[:, :k] @ c.T)
        p2p[lm[:, 0]] = lm[:, 1]
    return p2p


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", required=True)
    ap.add_argument("--split", choices=["train", "held-out"], default="train")
    ap.add_argument("--per-source", type=int, default=6)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    warnings.simplefilter("ignore", RuntimeWarning)
    shapes = os.path.join(a.data, "vtx_5k")
    vts = lambda n: np.loadtxt(os.path.join(shapes, "corres", n + ".vts"), dtype=np.int64) - 1
    pairs = [l.split() for l in open(os.path.join(a.data, "test_pairs_in_this_split.txt")) if l.strip()]
    by_src = {}
    for s, t in pairs:
        if s.endswith("_01") == (a.split == "train"):
            by_src.setdefault(s, []).append(t)
    rows, t0 = [], time.time()
    for s in sorted(by_src):
        src = adjmap.read_mesh(os.path.join(shapes, s + ".off"))
        bs = src.basis(100)
        for t in by_src[s][: a.per_source]:
            tgt = adjmap.read_mesh(os.path.join(shapes, t + ".off"))
            bt = tgt.basis(100)
            vs, vt = vts(s), vts(t)
            gt = np.stack([vs, vt], axis=1)
            lm = fps_landmarks(src, vs, vt, 5)
            ev = lambda p: adjmap.evaluate(p, src, tgt, gt=gt, samples=0)["mean_geodesic_error"]
            base = adjmap.match(src, tgt, landmarks=lm, basis_src=bs, basis_tgt=bt,
                                landmark_restart="never").p2p
            row = {"src": s, "tgt": t, "no_restart": ev(base)}
            for k0, k1, emb in GRID:
                row[f"{emb}_{k0}_{k1}"] = ev(restart(base.copy(), bs, bt, k0, k1, lm, emb))
            rows.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    keys = [k for k in rows[0] if k not in ("src", "tgt")]
    summary = {k: {"mean": float(np.mean([r[k] for r in rows])),
                   "above_0.1": int(sum(r[k] > 0.1 for r in rows)),
                   "worst": float(max(r[k] for r in rows))} for k in keys}
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    report = {"provenance": {"command": " ".join(sys.argv), "commit": commit,
                             "date": datetime.datetime.now(datetime.timezone.utc).strftime(
                                 "%Y-%m-%d %H:%M:%S UTC"),
                             "load": os.getloadavg()[0], "seconds": time.time() - t0,
                             "split": a.split},
              "summary": summary, "pairs": rows}
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(report, f, indent=1)
    for k in keys:
        print(f"{k:22s} {summary[k]['mean']:.4f} {summary[k]['above_0.1']:2d} {summary[k]['worst']:.4f}")


if __name__ == "__main__":
    main()
