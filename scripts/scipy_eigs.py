#!/usr/bin/env python3
"""Reference timing of scipy's eigsh on matrices exported by
`cargo xtask bench-eigs --export-npy DIR`.

usage: scipy_eigs.py DIR K [SIGMA]   (SIGMA default -0.01, as in pyFM)

Prints one JSON object: seconds (eigsh wall time, factorisation included),
peak_rss_mb (process peak), max_residual (max_i ||W phi - lam A phi|| / ||A phi||,
the same metric as ours), eigenvalues, and, when DIR holds ours_* arrays, the
comparison: max relative eigenvalue difference and the smallest cosine of the
principal angles per eigenvalue cluster (A-inner product).
"""
import json
import resource
import sys
import time

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh


def load(d):
    r = np.load(f"{d}/W_rows.npy")
    c = np.load(f"{d}/W_cols.npy")
    v = np.load(f"{d}/W_vals.npy")
    a = np.load(f"{d}/A_diag.npy")
    n = a.shape[0]
    W = sp.csc_matrix((v, (r, c)), shape=(n, n))
    A = sp.diags(a).tocsc()
    return W, A, a


def clusters(vals, rtol):
    scale = max(abs(vals).max(), 1e-300)
    out, start = [], 0
    for i in range(1, len(vals) + 1):
        if i == len(vals) or abs(vals[i] - vals[i - 1]) > rtol * scale:
            out.append((start, i))
            start = i
    return out


def main():
    d, k = sys.argv[1], int(sys.argv[2])
    sigma = float(sys.argv[3]) if len(sys.argv) > 3 else -0.01
    W, A, a = load(d)
    t0 = time.perf_counter()
    vals, vecs = eigsh(W, k=k, M=A, sigma=sigma, which="LM")
    secs = time.perf_counter() - t0
    order = np.argsort(vals)
    vals, vecs = vals[order], vecs[:, order]
    WV = W @ vecs
    AV = vecs * a[:, None]
    res = np.linalg.norm(WV - AV * vals[None, :], axis=0) / np.linalg.norm(AV, axis=0)
    out = {
        "seconds": secs,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "max_residual": float(res.max()),
        "sigma": sigma,
        "eigenvalues": vals.tolist(),
    }
    try:
        ov = np.load(f"{d}/ours_eigenvalues.npy")
        ovec = np.load(f"{d}/ours_vectors.npy").reshape((k, -1)).T  # column-major n x k
        scale = max(abs(vals).max(), 1e-300)
        out["max_eig_rel_diff"] = float(np.max(np.abs(ov - vals) / np.maximum(np.abs(vals), scale * 1e-3)))
        worst = 1.0
        # skip the last cluster: it may be cut at k differently
        cl = clusters(vals, 1e-6)
        for s, e in cl[:-1]:
            g = ovec[:, s:e].T @ (vecs[:, s:e] * a[:, None])
            worst = min(worst, float(np.linalg.svd(g, compute_uv=False).min()))
        out["min_principal_cos"] = worst
    except FileNotFoundError:
        pass
    print(json.dumps(out))


if __name__ == "__main__":
    main()
