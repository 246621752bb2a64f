#!/usr/bin/env bash
# Like-for-like wall time of `adjmap match` for several builds, same pairs,
# same thread counts, runs alternating between the builds (median of 3).
# One JSON line per run on stdout.
#
#   compare_binaries.sh DATA_DIR "SRC TGT" [...] -- LABEL=ADJMAP_BINARY ...
#
# e.g. xtask/scripts/timing/compare_binaries.sh ../shared/data/FAUST_r/vtx_5k \
#        "tr_reg_021 tr_reg_023" -- 8ad971f=/tmp/old/adjmap 79783d5=target/release/adjmap
set -euo pipefail
data=$1; shift
pairs=()
while [[ $1 != -- ]]; do pairs+=("$1"); shift; done
shift
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for pair in "${pairs[@]}"; do
  read -r s t <<<"$pair"
  for lb in "$@"; do "${lb#*=}" --threads 1 match "$data/$s.off" "$data/$t.off" -o "$out/o" >/dev/null 2>&1; done # warm the basis cache
  for threads in 1 2; do
    for rep in 1 2 3; do
      for lb in "$@"; do
        t0=$(date +%s.%N)
        "${lb#*=}" --threads "$threads" match "$data/$s.off" "$data/$t.off" -o "$out/o" >/dev/null 2>&1
        t1=$(date +%s.%N)
        python3 - "$out/o/summary.json" "${lb%%=*}" "$s" "$t" "$threads" "$rep" "$t0" "$t1" <<'PY'
import json, sys
f, label, s, t, threads, rep, t0, t1 = sys.argv[1:]
d = json.load(open(f))
p = d["init"]["stage_seconds"]
print(json.dumps({"build": label, "pair": [s, t], "threads": int(threads), "rep": int(rep),
                  "wall": round(float(t1) - float(t0), 3),
                  "pipeline": round(d["stage_seconds"]["pipeline"], 3),
                  "zoomout": round(p["zoomout"], 3), "check": round(p["check"], 3),
                  "refined": sum(c["refined"] is not None for c in d["init"]["orientation_candidates"])}))
PY
      done
    done
  done
done
