#!/usr/bin/env bash
# Side-by-side eigensolver benchmark: ours (cargo xtask bench-eigs) vs scipy
# eigsh(W, k, M=A, sigma=-0.01) on the same exported matrices.
#
# usage: [REPEATS=N] scripts/compare_scipy.sh [THREADS] [K...]
#   Meshes: FAUST tr_reg_000, SCAPE mesh000, TOSCA cat0 (from /work/shared/data,
#   read in place, never copied) and a ~160k icosphere; K default 60 100 200.
#   Results: target/eigs-bench/results.jsonl and a markdown table on stdout.
# Runs serially; numbers are noisy on a shared machine (±10 % between single
# runs here), so REPEATS=N (default 1) runs every (mesh, k) N times, ours and
# scipy back to back each time, and the table shows the median times (other
# columns from the run with our median time).
set -euo pipefail
cd "$(dirname "$0")/.."
THREADS=${1:-1}
shift || true
KS=${*:-60 100 200}
DATA=${DATA:-/work/shared/data}
VENV=${VENV:-target/scipy-venv}
OUT=${OUT:-target/eigs-bench}
REPEATS=${REPEATS:-1}
# scipy's BLAS gets the same thread budget as ours (oversubscription on a
# shared 2-core machine otherwise inflates scipy's times several-fold).
export OMP_NUM_THREADS=$THREADS OPENBLAS_NUM_THREADS=$THREADS MKL_NUM_THREADS=$THREADS
mkdir -p "$OUT"
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q numpy scipy
fi
if [ -z "${BIN:-}" ]; then
  cargo build --release -q -p xtask
  BIN=target/release/xtask
fi
MESHES=(${MESHES:-"$DATA/FAUST/tr_reg_000.off" "$DATA/SCAPE_orig/mesh000.off" "$DATA/TOSCA_hires/cat0.off" "sphere:160000"})
: > "$OUT/results.jsonl"
for m in "${MESHES[@]}"; do
  for k in $KS; do
    for _ in $(seq "$REPEATS"); do
      dir="$OUT/npy"
      rm -rf "$dir"
      SCIPY_PYTHON="$VENV/bin/python" "$BIN" bench-eigs --mesh "$m" --k "$k" --threads "$THREADS" \
        --export-npy "$dir" --scipy --no-eigenvalues >> "$OUT/results.jsonl"
      tail -n1 "$OUT/results.jsonl" | cut -c1-200 >&2
    done
  done
done
rm -rf "$OUT/npy"
"$VENV/bin/python" - "$OUT/results.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
groups = {}
for r in rows:
    groups.setdefault((r["mesh"], r["k"]), []).append(r)
def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2] if len(xs) % 2 else 0.5 * (xs[len(xs) // 2 - 1] + xs[len(xs) // 2])
print("| mesh | n | k | runs | ours s | scipy s | speed-up | ours max res | scipy max res | ours peak MB | scipy peak MB | max eig rel diff | min cos |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for (mesh, k), rs in groups.items():
    ours = median([r["seconds"] for r in rs])
    theirs = median([r["scipy"]["seconds"] for r in rs])
    r = min(rs, key=lambda r: abs(r["seconds"] - ours))
    s = r["scipy"]
    print(f"| {mesh.split('/')[-1]} | {r['n_vertices']} | {k} | {len(rs)} | {ours:.3f} | {theirs:.3f} | "
          f"{theirs/ours:.2f}x | {max(x['max_residual'] for x in rs):.1e} | {min(x['scipy']['max_residual'] for x in rs):.1e} | "
          f"{r.get('peak_rss_mb', float('nan')):.0f} | {s['peak_rss_mb']:.0f} | {s.get('max_eig_rel_diff', float('nan')):.1e} | {s.get('min_principal_cos', float('nan')):.10f} |")
PY
