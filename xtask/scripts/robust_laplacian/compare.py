#!/usr/bin/env python3
"""Side by side: our robust / point-cloud Laplacian against the
`robust_laplacian` package (Sharp & Crane 2020) on the same inputs.

    pip install robust_laplacian scipy numpy
    cargo build --release -p dec-operators --example dump_robust_laplacian
    python3 xtask/scripts/robust_laplacian/compare.py IN [IN ...] [--k 30] [--json]

For every input (a mesh, or a faceless file = point cloud) it runs our
example binary, builds robust_laplacian's (L, M) from the same positions
(and faces), and compares the smallest k generalized eigenvalues of
L φ = λ M φ (scipy eigsh, shift-invert at -1e-8), the total mass and the
matrices' row sums. Prints one JSON line per input.
"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import robust_laplacian
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

ROOT = Path(__file__).resolve().parents[3]
DUMP = ROOT / "target/release/examples/dump_robust_laplacian"


def ours(path, prefix):
    subprocess.run([str(DUMP), str(path), str(prefix)], check=True, capture_output=True)
    v = np.loadtxt(f"{prefix}.V.txt", ndmin=2)
    ftxt = Path(f"{prefix}.F.txt").read_text().strip()
    f = np.loadtxt(f"{prefix}.F.txt", dtype=np.int64, ndmin=2) if ftxt else None
    w = np.loadtxt(f"{prefix}.W.txt", ndmin=2)
    n = len(v)
    W = sp.csc_matrix((w[:, 2], (w[:, 0].astype(int), w[:, 1].astype(int))), shape=(n, n))
    m = np.loadtxt(f"{prefix}.M.txt")
    return v, f, W, m


def spectrum(L, M, k):
    vals = eigsh(L, k=k, M=M, sigma=-1e-8, which="LM", return_eigenvectors=False)
    return np.sort(vals)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    k = 30
    if "--k" in sys.argv:
        k = int(sys.argv[sys.argv.index("--k") + 1])
        args = [a for a in args if a != str(k)]
    with tempfile.TemporaryDirectory() as tmp:
        for i, path in enumerate(args):
            v, f, W, m = ours(path, Path(tmp) / f"in{i}")
            if f is None:
                L, M = robust_laplacian.point_cloud_laplacian(v)
                kind = "point cloud"
            else:
                L, M = robust_laplacian.mesh_laplacian(v, f)
                kind = "mesh"
            M = sp.diags(M.diagonal()) if sp.issparse(M) else sp.diags(M)
            a = spectrum(W.tocsc(), sp.diags(m).tocsc(), k)
            b = spectrum(L.tocsc(), M.tocsc(), k)
            rel = np.abs(a[1:] - b[1:]) / np.abs(b[1:])
            print(json.dumps({
                "input": str(path), "kind": kind, "n": len(v), "k": k,
                "mass_ours": float(m.sum()), "mass_theirs": float(M.diagonal().sum()),
                "eig_ours": a[1:9].tolist(), "eig_theirs": b[1:9].tolist(),
                "eig_max_rel_diff": float(rel.max()), "eig_median_rel_diff": float(np.median(rel)),
                "W_row_sum_max": float(np.abs(W.sum(axis=1)).max()),
                "L_vs_W_max_abs_diff": float(abs(L - W).max()) if L.shape == W.shape else None,
            }))


if __name__ == "__main__":
    main()
