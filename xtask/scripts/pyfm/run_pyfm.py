#!/usr/bin/env python3
"""Run pyFM's (pip package `pyfmaps`) standard functional-map pipeline on a list
of shape pairs and write, per pair and per variant, the point-to-point map
SRC -> TGT as plain 0-based text (line i = vertex of TGT matched to vertex i of
SRC; the format `adjmap eval` reads) plus a JSON file of per-stage wall times.

Direction: pyFM's `get_p2p()` returns `p2p_21`, which maps mesh2 vertices to
mesh1 vertices (FM_12 maps functions on mesh1 to functions on mesh2). We load
mesh1 = TGT and mesh2 = SRC, so `p2p_21` is exactly T : SRC -> TGT, the
direction `adjmap match SRC TGT` writes and `adjmap eval --src SRC --tgt TGT`
expects. `--swap-direction` writes instead the reverse map TGT -> SRC
(p2p of FM_12^T, n_tgt lines; ZoomOut maps only), for the direction check:
read as SRC -> TGT it must give a large error, read as TGT -> SRC a small one.

Pipeline (pyFM README / issue #4):
  TriMesh.load(area_normalize=True, center=True)
  preprocess(n_descr=100, descr_type='WKS', subsample_step=S, k_process=K,
             k_descr=K, landmarks=None)                  # eigsh(sigma=-0.01)
  fit(K=(k_init, k_init), w_descr=1, w_lap=1e-2, w_dcomm=1e-1, w_orient=W,
      optinit='zeros')                                   # L-BFGS-B
  zoomout_refine(nit=(k_final-k_init)//step, step=step)  # full resolution
  get_p2p(FM_zo)
  [optional, --icp-nit N: icp_refine(nit=N) of the fitted map + get_p2p, a separate
   refinement as in the README, written as <variant>_icp.txt]
  [optional, --also-subsample N: zoomout_refine(..., subsample=N) from the same fit,
   written as <variant>_zo_sub<N>.txt (adjmap's ZoomOut uses 1000 samples)]

Usage:
  run_pyfm.py --out DIR --pair SRC.off TGT.off NAME [--pair ...]
  run_pyfm.py --out DIR --faust DATA_DIR [--n-pairs N]

Writes DIR/<NAME>/<variant>.txt ([<variant>_icp.txt]) and DIR/pyfm_timings.json:
  (stage_seconds = wall, stage_cpu_seconds = process CPU time: on a loaded machine
   the two differ)
  {"pyfm_version", "settings", "threads", "pairs": [{"name", "src", "tgt",
   "n_src", "n_tgt", "stage_seconds": {"load", "basis", "descriptors"}, "stage_cpu_seconds",
   "variants": {"<variant>": {"map", "w_orient", "fm_shape", "stage_seconds": {"fit",
   "zoomout", "p2p"}}, "<variant>_icp": {... "stage_seconds": {"fit", "icp", "p2p"}}},
   "seconds_total"}]}
Cost: dominated by eigsh (O(n k) per Lanczos step with a sparse LU) and
ZoomOut's nit nearest-neighbour searches over n points in dimension <= k_final.
"""

import argparse
import importlib.metadata
import json
import os
import sys
import time


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--pair", nargs=3, action="append", metavar=("SRC", "TGT", "NAME"), default=[])
    p.add_argument("--faust", help="FAUST_r data dir (uses test_pairs_in_this_split.txt)")
    p.add_argument("--n-pairs", type=int, default=0, help="first N FAUST pairs (0 = all)")
    p.add_argument("--k-basis", type=int, default=100, help="eigenpairs computed (k_process = k_descr)")
    p.add_argument("--k-init", type=int, default=20)
    p.add_argument("--k-final", type=int, default=100)
    p.add_argument("--zo-step", type=int, default=1)
    p.add_argument("--n-descr", type=int, default=100)
    p.add_argument("--subsample-step", type=int, default=1)
    p.add_argument(
        "--icp-nit",
        type=int,
        default=0,
        help="also refine the fitted map by ICP (nit iterations, k_init) -> <variant>_icp.txt (0 = none)",
    )
    p.add_argument(
        "--variants",
        default="pyfm,pyfm_orient",
        help="comma list from: pyfm (w_orient=0), pyfm_orient (w_orient=1)",
    )
    p.add_argument(
        "--also-subsample",
        type=int,
        default=0,
        help="also run ZoomOut on N farthest-point samples per shape (as adjmap does, default 1000 there)"
        " from the same fit -> <variant>_zo_sub<N>.txt (0 = no)",
    )
    p.add_argument("--legacy-weights", action="store_true", help="fit(normalize_weights=False)")
    p.add_argument("--swap-direction", action="store_true", help="write the WRONG direction (check only)")
    return p.parse_args(argv)


VARIANT_W_ORIENT = {"pyfm": 0.0, "pyfm_orient": 1.0}


class Clock:
    """Wall (perf_counter) and CPU (process_time: all threads of this process) seconds."""

    def __init__(self):
        self.w, self.c = time.perf_counter(), time.process_time()

    def stop(self, wall, cpu, key):
        wall[key] = time.perf_counter() - self.w
        cpu[key] = time.process_time() - self.c


def euclidean_fps(vertices, size):
    """Deterministic Euclidean farthest-point sampling from vertex 0: (size,) indices into
    the (n, 3) vertices. Cost O(size * n)."""
    import numpy as np

    n = vertices.shape[0]
    size = min(size, n)
    out = np.empty(size, dtype=np.int64)
    out[0] = 0
    d = np.linalg.norm(vertices - vertices[0], axis=1)
    for t in range(1, size):
        out[t] = int(np.argmax(d))
        d = np.minimum(d, np.linalg.norm(vertices - vertices[out[t]], axis=1))
    return out


def faust_pairs(data_dir, n):
    pairs = []
    with open(os.path.join(data_dir, "test_pairs_in_this_split.txt")) as f:
        for line in f:
            parts = line.split()
            if len(parts) != 2:
                continue
            a, b = parts
            pairs.append(
                (
                    os.path.join(data_dir, "vtx_5k", a + ".off"),
                    os.path.join(data_dir, "vtx_5k", b + ".off"),
                    f"{a}__{b}",
                )
            )
    return pairs[:n] if n > 0 else pairs


def main(argv):
    args = parse_args(argv)
    variants = [v for v in args.variants.split(",") if v]
    for v in variants:
        if v not in VARIANT_W_ORIENT:
            print(f"unknown variant {v!r}; known: {sorted(VARIANT_W_ORIENT)}", file=sys.stderr)
            return 2
    if args.k_final < args.k_init or (args.k_final - args.k_init) % args.zo_step != 0:
        print("k_final - k_init must be a non-negative multiple of --zo-step", file=sys.stderr)
        return 2
    pairs = list(map(tuple, args.pair))
    if args.faust:
        pairs += faust_pairs(args.faust, args.n_pairs)
    if not pairs:
        print("no pairs given (--pair or --faust)", file=sys.stderr)
        return 2

    import numpy as np
    import pyFM.refine
    from pyFM import spectral
    from pyFM.functional import FunctionalMapping
    from pyFM.mesh import TriMesh

    try:
        from threadpoolctl import threadpool_info

        blas = [{k: d.get(k) for k in ("internal_api", "num_threads", "version")} for d in threadpool_info()]
    except ImportError:  # threadpoolctl is optional
        blas = None

    os.makedirs(args.out, exist_ok=True)
    nit = (args.k_final - args.k_init) // args.zo_step
    report = {
        "pyfm_version": importlib.metadata.version("pyfmaps"),
        "numpy_version": np.__version__,
        "settings": {
            "k_basis": args.k_basis,
            "k_init": args.k_init,
            "k_final": args.k_final,
            "zoomout_nit": nit,
            "zoomout_step": args.zo_step,
            "zoomout_subsample": None,
            "n_descr": args.n_descr,
            "subsample_step": args.subsample_step,
            "descr_type": "WKS",
            "w_descr": 1.0,
            "w_lap": 1e-2,
            "w_dcomm": 1e-1,
            "optinit": "zeros",
            "normalize_weights": not args.legacy_weights,
            "icp_nit": args.icp_nit,
            "also_subsample": args.also_subsample,
            "direction": "TGT->SRC (reverse map, direction check)" if args.swap_direction else "SRC->TGT",
        },
        "threads": {
            k: os.environ.get(k) for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
        },
        "blas": blas,
        "pairs": [],
    }

    for i, (src, tgt, name) in enumerate(pairs):
        t_pair = time.perf_counter()
        st, st_cpu = {}, {}
        t0 = Clock()
        # mesh1 = TGT, mesh2 = SRC  =>  p2p_21 : SRC -> TGT
        mesh1 = TriMesh.load(tgt, area_normalize=True, center=True)
        mesh2 = TriMesh.load(src, area_normalize=True, center=True)
        t0.stop(st, st_cpu, "load")

        model = FunctionalMapping(mesh1, mesh2)
        # FunctionalMapping deep-copies its meshes: work on the copies it holds
        mesh1, mesh2 = model.mesh1, model.mesh2
        t0 = Clock()
        mesh1.process(args.k_basis)
        mesh2.process(args.k_basis)
        t0.stop(st, st_cpu, "basis")

        t0 = Clock()
        model.preprocess(
            n_descr=args.n_descr,
            descr_type="WKS",
            landmarks=None,
            subsample_step=args.subsample_step,
            k_process=args.k_basis,
            k_descr=args.k_basis,
        )  # spectra already computed: process() only truncates
        t0.stop(st, st_cpu, "descriptors")

        entry = {
            "name": name,
            "src": src,
            "tgt": tgt,
            "n_src": int(mesh2.n_vertices),
            "n_tgt": int(mesh1.n_vertices),
            "stage_seconds": st,
            "stage_cpu_seconds": st_cpu,
            "variants": {},
        }
        pair_dir = os.path.join(args.out, name)
        os.makedirs(pair_dir, exist_ok=True)
        for v in variants:
            vs, vs_cpu = {}, {}
            t0 = Clock()
            model.fit(
                K=(args.k_init, args.k_init),
                w_descr=1e0,
                w_lap=1e-2,
                w_dcomm=1e-1,
                w_orient=VARIANT_W_ORIENT[v],
                optinit="zeros",
                normalize_weights=not args.legacy_weights,
            )
            t0.stop(vs, vs_cpu, "fit")
            fm = model.FM_12
            if args.icp_nit > 0:
                # README: ICP is a separate refinement of the fitted k_init map (not chained
                # with ZoomOut); its map is written as <variant>_icp.txt
                is_, is_cpu = {"fit": vs["fit"]}, {"fit": vs_cpu["fit"]}
                t0 = Clock()
                fm_icp = model.icp_refine(FM=fm, nit=args.icp_nit)
                t0.stop(is_, is_cpu, "icp")
                t0 = Clock()
                p2p_icp = np.asarray(model.get_p2p(FM=fm_icp))
                t0.stop(is_, is_cpu, "p2p")
                icp_map = os.path.join(pair_dir, f"{v}_icp.txt")
                np.savetxt(icp_map, p2p_icp.astype(np.int64), fmt="%d")
                entry["variants"][f"{v}_icp"] = {
                    "map": icp_map,
                    "w_orient": VARIANT_W_ORIENT[v],
                    "stage_seconds": is_,
                    "stage_cpu_seconds": is_cpu,
                    "fm_shape": list(fm_icp.shape),
                }
            if args.also_subsample > 0 and nit > 0 and not args.swap_direction:
                # ZoomOut's nearest-neighbour searches on N farthest-point samples per shape,
                # final p2p on all vertices (the sampling is part of the zoomout stage). pyFM's
                # own FPS starts at a random vertex (unseeded): use a deterministic Euclidean
                # FPS from vertex 0 instead, and pyFM's mesh_zoomout_refine with those samples.
                ss, ss_cpu = {"fit": vs["fit"]}, {"fit": vs_cpu["fit"]}
                t0 = Clock()
                sub = (
                    euclidean_fps(mesh1.vertices, args.also_subsample),
                    euclidean_fps(mesh2.vertices, args.also_subsample),
                )
                fm_sub = pyFM.refine.mesh_zoomout_refine(
                    fm, mesh1, mesh2, nit, step=args.zo_step, subsample=sub, verbose=False
                )
                t0.stop(ss, ss_cpu, "zoomout")
                t0 = Clock()
                p2p_sub = np.asarray(model.get_p2p(FM=fm_sub))
                t0.stop(ss, ss_cpu, "p2p")
                key = f"{v}_zo_sub{args.also_subsample}"
                sub_map = os.path.join(pair_dir, f"{key}.txt")
                np.savetxt(sub_map, p2p_sub.astype(np.int64), fmt="%d")
                entry["variants"][key] = {
                    "map": sub_map,
                    "w_orient": VARIANT_W_ORIENT[v],
                    "stage_seconds": ss,
                    "stage_cpu_seconds": ss_cpu,
                    "fm_shape": list(fm_sub.shape),
                }
            t0 = Clock()
            fm_zo = model.zoomout_refine(FM=fm, nit=nit, step=args.zo_step) if nit > 0 else fm
            t0.stop(vs, vs_cpu, "zoomout")
            t0 = Clock()
            if args.swap_direction:
                # the reverse map: FM_21 ~ FM_12^T (orthonormal bases), whose p2p maps
                # mesh1 -> mesh2 = TGT -> SRC (n_tgt lines). Read as SRC -> TGT it must be
                # garbage (equal vertex counts), read as TGT -> SRC it must be good.
                p2p = np.asarray(spectral.mesh_FM_to_p2p(fm_zo.T, mesh2, mesh1))
            else:
                p2p = np.asarray(model.get_p2p(FM=fm_zo))
            t0.stop(vs, vs_cpu, "p2p")
            if not args.swap_direction and p2p.shape[0] != mesh2.n_vertices:
                print(f"{name}: p2p has {p2p.shape[0]} rows, SRC has {mesh2.n_vertices}", file=sys.stderr)
                return 1
            out_map = os.path.join(pair_dir, f"{v}.txt")
            np.savetxt(out_map, p2p.astype(np.int64), fmt="%d")
            entry["variants"][v] = {
                "map": out_map,
                "w_orient": VARIANT_W_ORIENT[v],
                "stage_seconds": vs,
                "stage_cpu_seconds": vs_cpu,
                "fm_shape": list(fm_zo.shape),
            }
        entry["seconds_total"] = time.perf_counter() - t_pair
        report["pairs"].append(entry)
        print(
            f"[{i + 1}/{len(pairs)}] {name}: "
            + " ".join(f"{k}={x:.2f}" for k, x in st.items())
            + " | "
            + " | ".join(
                f"{v}: " + " ".join(f"{k}={x:.2f}" for k, x in e["stage_seconds"].items())
                for v, e in entry["variants"].items()
            )
            + f" | total {entry['seconds_total']:.1f}s",
            file=sys.stderr,
            flush=True,
        )
        # write after every pair so a run cut short still leaves its numbers
        with open(os.path.join(args.out, "pyfm_timings.json"), "w") as f:
            json.dump(report, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
