#!/usr/bin/env bash
# How good `adjmap match`'s time left is: `adjmap --progress log match` on TOSCA cat0 -> cat6
# (27.9k vertices) and on FAUST pairs subdivided to 172k (also on one thread), 248k, 441k and
# 992k vertices per shape
# (`cargo xtask bench-scale --save`, shared connectivity, so `--gt-identity` is their ground
# truth; 200 evaluation samples), each with a cold basis cache. One JSON line per run on stdout,
# after a provenance line: every status line (stage, elapsed, predicted time left, the error of
# the predicted total against the run's own total), the stage seconds of summary.json, the
# peak RSS, the error bracket.
#
#   usage: xtask/scripts/scale/eta.sh DATA        (DATA holds FAUST/ and TOSCA_hires/)
#   env:   ETA_RUNS  space-separated run names to do (default: all six below)
#   env:   ADJMAP, XTASK  binaries (default ${CARGO_TARGET_DIR:-<repo>/target}/release/{adjmap,xtask})
#   needs: python3 (standard library), GNU time, about 9 GB of memory, 15 min on 2 cores
set -euo pipefail
data="$(cd "$1" && pwd)"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
bin="${CARGO_TARGET_DIR:-$repo/target}/release"
adjmap="${ADJMAP:-$bin/adjmap}"
xtask="${XTASK:-$bin/xtask}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
. "$here/../lib/provenance.sh"
provenance_git "$repo"
printf '{"provenance": {"commit": "%s", "git_dirty": %s, "date": "%s", "load": "%s", "command": "xtask/scripts/scale/eta.sh DATA", "threads": "adjmap default (every core)"}}\n' \
  "$commit" "$dirty" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(cut -d' ' -f1-3 /proc/loadavg)"

wanted() { [ -z "${ETA_RUNS:-}" ] || [[ " $ETA_RUNS " == *" $1 "* ]]; }

run() { # NAME SRC TGT [adjmap match options]
  local name=$1 src=$2 tgt=$3
  shift 3
  wanted "$name" || return 0
  local d0 l0 d1 l1
  d0="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  l0="$(cut -d' ' -f1-3 /proc/loadavg)"
  /usr/bin/time -f "%M" -o "$work/$name.rss" "$adjmap" --cache "$work/cache-$name" --progress log \
    match "$src" "$tgt" -o "$work/$name" "$@" 2> "$work/$name.err" > /dev/null
  d1="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  l1="$(cut -d' ' -f1-3 /proc/loadavg)"
  python3 - "$work" "$name" "$src" "$tgt" "$d0/$d1" "$l0" "$l1" "$*" <<'PY'
import json, re, sys
work, name, src, tgt, dates, l0, l1, extra = sys.argv[1:]
def secs(s):
    return sum(int(v) * 60 ** i for i, v in enumerate(reversed(s.split(':'))))
s = json.load(open(f'{work}/{name}/summary.json'))
lines = []
for l in open(f'{work}/{name}.err'):
    m = re.match(r'adjmap match: \[(\d+)/(\d+)\] (\S+) · (\S+) elapsed · ~(\S+) left', l)
    if m:
        total = secs(m[4]) + secs(m[5])
        lines.append({"stage": m[3], "index": int(m[1]), "of": int(m[2]),
                      "elapsed_s": secs(m[4]), "predicted_left_s": secs(m[5]),
                      "predicted_total_s": total,
                      "error_of_predicted_total": round((total - s["seconds"]) / s["seconds"], 3)})
ev = s.get("evaluation") or {}
print(json.dumps({"run": name, "src": src.split('/')[-1], "tgt": tgt.split('/')[-1], "options": extra,
    "n_src": s["n_src"], "n_tgt": s["n_tgt"], "threads": s["settings"]["threads"],
    "seconds": s["seconds"], "stage_seconds": s["stage_seconds"], "status_lines": lines,
    "peak_rss_kb": int(open(f'{work}/{name}.rss').read().split()[-1]),
    "mean_geodesic_error": ev.get("mean_geodesic_error"),
    "mean_geodesic_error_upper": ev.get("mean_geodesic_error_upper"),
    "n_bounded": ev.get("n_bounded"), "date": dates, "load_before_after": [l0, l1]}))
PY
}

pair() { # NAME SRC TGT M [options]: the FAUST pair subdivided M times, then `run`
  local name=$1 src=$2 tgt=$3 m=$4
  shift 4
  wanted "$name" || return 0
  "$xtask" bench-scale --data "$data/FAUST" --src "$src" --tgt "$tgt" --subdivide "$m" --save "$work/m$m" > /dev/null
  run "$name" "$work/m$m/$src.ply" "$work/m$m/$tgt.ply" --gt-identity --samples 200 "$@"
  rm -rf "$work/m$m" "$work/$name" "$work/cache-$name"
}

run tosca_cat0_cat6 "$data/TOSCA_hires/cat0.off" "$data/TOSCA_hires/cat6.off" --no-pictures
pair faust_000_001_172k tr_reg_000 tr_reg_001 5
pair faust_000_001_172k_1thread tr_reg_000 tr_reg_001 5 --threads 1
pair faust_017_018_248k tr_reg_017 tr_reg_018 6
pair faust_007_012_441k tr_reg_007 tr_reg_012 8
pair faust_000_001_992k tr_reg_000 tr_reg_001 12
