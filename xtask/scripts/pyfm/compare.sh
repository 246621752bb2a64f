#!/usr/bin/env bash
# Side-by-side of pyFM (pip `pyfmaps`) and adjmap on the same pairs, every map evaluated by
# OUR evaluator (`adjmap eval --json`, exact geodesics), both tools on THREADS threads (default 1).
#
#   usage: xtask/scripts/pyfm/compare.sh DATA_DIR N_PAIRS [OUT_DIR]
#     DATA_DIR = FAUST_r dir (vtx_5k/, corres/, test_pairs_in_this_split.txt): first N_PAIRS
#                test pairs (0 = all 69), ground truth A.vts[k] <-> B.vts[k]; flips from a
#                second evaluation against the symmetric ground truth (A.vts <-> B.sym.vts),
#                run only for maps whose direct error is > 0.1 (the flip rule's minimum)
#     DATA_DIR = TOSCA_hires dir (cat0.off, cat6.off): the pair cat0 -> cat6, identity ground
#                truth (`--gt-identity`: vertex i <-> i, same vertex count); N_PAIRS ignored
#   env: ADJMAP   adjmap binary   (default ${CARGO_TARGET_DIR:-<repo>/target}/release/adjmap)
#        PYFM_PY  venv python     (default: the one setup.sh creates/prints)
#        SAMPLES  eval samples    (default 1000; 0 = every ground-truth vertex)
#        OURS_METHODS  adjmap --method values (default "adjoint standard")
#        PYFM_VARIANTS  run_pyfm.py --variants (default "pyfm,pyfm_orient")
#        PYFM_ICP_NIT   also an ICP refinement of pyFM's fit, written as <variant>_icp (default 0;
#                       TOSCA default 10)
#        PYFM_ALSO_SUBSAMPLE  also pyFM ZoomOut on N FPS samples, <variant>_zo_sub<N> (default 0)
#        THREADS  threads for both tools (default 1: OMP/OPENBLAS/MKL/RAYON limits and
#                 adjmap --threads 1; N: the same limits at N, adjmap --threads N)
#        SKIP_PYFM=1 / SKIP_OURS=1  reuse maps already in OUT_DIR
#   writes OUT_DIR/{ours/<method>/<pair>/, pyfm/<pair>/<variant>.txt, pyfm/pyfm_timings.json,
#          eval/*.json, uptime.log, compare.json, compare.md}
#   cost: per 5k pair ~2-3 s (adjmap, per method) + ~40 s (pyFM, both variants, full-resolution
#         ZoomOut) + 0.2-6 s per evaluation (exact geodesics get slower as errors grow; a
#         symmetric-GT evaluation is 10-20 s); TOSCA cat0->cat6 (27 894 vertices) is minutes.
#   needs: python3 (standard library), /usr/bin/time, the adjmap release binary
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
[ $# -ge 2 ] || { sed -n 2,27p "$0" >&2; exit 2; }
data="$(cd "$1" && pwd)"
npairs="$2"
out="${3:-${CARGO_TARGET_DIR:-$repo/target}/pyfm-compare/$(basename "$data")}"
adjmap="${ADJMAP:-${CARGO_TARGET_DIR:-$repo/target}/release/adjmap}"
samples="${SAMPLES:-1000}"
methods="${OURS_METHODS:-adjoint standard}"
[ -x "$adjmap" ] || { echo "compare.sh: $adjmap missing; run: cargo build --release -p adjmap-cli" >&2; exit 1; }
if [ -z "${PYFM_PY:-}" ]; then PYFM_PY="$(bash "$here/setup.sh" | tail -n 1)"; fi
threads="${THREADS:-1}"
export OMP_NUM_THREADS="$threads" OPENBLAS_NUM_THREADS="$threads" MKL_NUM_THREADS="$threads" RAYON_NUM_THREADS="$threads"
mkdir -p "$out/ours" "$out/pyfm" "$out/eval"
log_load() { echo "$(date -u +%FT%TZ) $1 $(uptime)" >>"$out/uptime.log"; }

# ---- the pair list: lines "NAME SRC TGT GT_MODE GT_SRC GT_TGT GT_SYM_TGT"
pairs="$out/pairs.tsv"
: >"$pairs"
if [ -f "$data/test_pairs_in_this_split.txt" ]; then
  kind=faust
  n=0
  while read -r a b _; do
    [ -n "${a:-}" ] || continue
    n=$((n + 1))
    if [ "$npairs" -gt 0 ] && [ "$n" -gt "$npairs" ]; then break; fi
    printf '%s\t%s\t%s\tvts\t%s\t%s\t%s\n' "${a}__${b}" "$data/vtx_5k/$a.off" "$data/vtx_5k/$b.off" \
      "$data/vtx_5k/corres/$a.vts" "$data/vtx_5k/corres/$b.vts" "$data/vtx_5k/corres/$b.sym.vts" >>"$pairs"
  done <"$data/test_pairs_in_this_split.txt"
  [ -f "$data/vtx_5k/corres/$(head -n1 "$pairs" | cut -f1 | sed 's/__.*//').vts" ] || {
    # corres/ may sit beside vtx_5k/ instead of inside it
    sed -i "s#$data/vtx_5k/corres/#$data/corres/#g" "$pairs"
  }
elif [ -f "$data/cat0.off" ] && [ -f "$data/cat6.off" ]; then
  kind=tosca
  printf '%s\t%s\t%s\tidentity\t-\t-\t-\n' "cat0__cat6" "$data/cat0.off" "$data/cat6.off" >>"$pairs"
  : "${PYFM_ICP_NIT:=10}"
else
  echo "compare.sh: $data is neither FAUST_r (test_pairs_in_this_split.txt) nor TOSCA_hires (cat0.off, cat6.off)" >&2
  exit 1
fi
echo "compare.sh: $(wc -l <"$pairs") pairs ($kind) -> $out" >&2

# ---- ours: adjmap match, $threads thread(s), no basis cache (each pair computes both bases, as pyFM does)
if [ "${SKIP_OURS:-0}" != 1 ]; then
  log_load ours-start
  for m in $methods; do
    while IFS=$'\t' read -r name src tgt _; do
      d="$out/ours/$m/$name"
      mkdir -p "$d"
      # time.txt: "wall user sys" seconds of the whole command (process CPU = user + sys)
      /usr/bin/time -f '%e %U %S' -o "$d/time.txt" \
        "$adjmap" --threads "$threads" --no-cache -q --json match "$src" "$tgt" -o "$d" --method "$m" --no-pictures \
        >"$d/match.json" 2>"$d/match.stderr" || { echo "adjmap match failed on $name ($m), see $d/match.stderr" >&2; continue; }
      echo "ours/$m $name wall/user/sys $(cat "$d/time.txt") s" >&2
    done <"$pairs"
  done
  log_load ours-end
fi

# ---- pyFM
if [ "${SKIP_PYFM:-0}" != 1 ]; then
  log_load pyfm-start
  args=()
  while IFS=$'\t' read -r name src tgt _; do args+=(--pair "$src" "$tgt" "$name"); done <"$pairs"
  "$PYFM_PY" "$here/run_pyfm.py" --out "$out/pyfm" --variants "${PYFM_VARIANTS:-pyfm,pyfm_orient}" \
    --icp-nit "${PYFM_ICP_NIT:-0}" --also-subsample "${PYFM_ALSO_SUBSAMPLE:-0}" "${args[@]}"
  log_load pyfm-end
fi

# ---- evaluation: every map with adjmap eval --json (direct GT; FAUST also the symmetric GT)
log_load eval-start
evals="$out/eval/index.tsv"
: >"$evals"
while IFS=$'\t' read -r name src tgt mode gs gt gsym; do
  maps=()
  for m in $methods; do maps+=("ours_$m=$out/ours/$m/$name/map.txt"); done
  for f in "$out/pyfm/$name"/*.txt; do [ -f "$f" ] && maps+=("$(basename "$f" .txt)=$f"); done
  for entry in "${maps[@]}"; do
    tool="${entry%%=*}"
    map="${entry#*=}"
    [ -f "$map" ] || { echo "missing map $map" >&2; continue; }
    base="$out/eval/${name}__${tool}"
    if [ "$mode" = vts ]; then
      "$adjmap" --threads 1 -q --json eval "$map" --src "$src" --tgt "$tgt" --gt-vts "$gs" "$gt" \
        --samples "$samples" >"$base.json" 2>"$base.stderr" || echo "eval failed: $base.stderr" >&2
      # the symmetric ground truth only decides flips, and the flip rule needs a direct error
      # > 0.1 (fmap_core FLIP_MIN_DIRECT_ERROR); exact geodesics far from the source are slow
      # (10-20 s per 5k map), so evaluate against it only where a flip is possible
      if python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["mean_geodesic_error"] > 0.1 else 1)' "$base.json" 2>/dev/null; then
        "$adjmap" --threads 1 -q --json eval "$map" --src "$src" --tgt "$tgt" --gt-vts "$gs" "$gsym" \
          --samples "$samples" >"$base.sym.json" 2>"$base.sym.stderr" || echo "eval failed: $base.sym.stderr" >&2
      else
        rm -f "$base.sym.json"
      fi
    else
      "$adjmap" --threads 1 -q --json eval "$map" --src "$src" --tgt "$tgt" --gt-identity \
        --samples "$samples" >"$base.json" 2>"$base.stderr" || echo "eval failed: $base.stderr" >&2
    fi
    printf '%s\t%s\t%s\n' "$name" "$tool" "$base" >>"$evals"
  done
done <"$pairs"
log_load eval-end

# ---- tables
COMPARE_COMMAND="THREADS=$threads PYFM_VARIANTS=${PYFM_VARIANTS:-pyfm,pyfm_orient} PYFM_ALSO_SUBSAMPLE=${PYFM_ALSO_SUBSAMPLE:-0} OURS_METHODS=$methods compare.sh $* (maps made at the start: $(head -n1 "$out/uptime.log" | cut -d' ' -f1))" \
  python3 "$here/summarize.py" --out "$out" --kind "$kind" --samples "$samples" --methods "$methods"
echo "compare.sh: wrote $out/compare.json and $out/compare.md" >&2
