#!/usr/bin/env bash
# How far a point cloud's low Laplace spectrum is from its mesh's: per mesh, its vertices as an
# XYZ cloud (file order), `adjmap basis` on both (the mesh: cotangent Laplacian; the cloud: the
# point-cloud Laplacian, the defaults of `adjmap match`), and the relative deviations
# λ_cloud/λ_mesh − 1 of eigenvalues 1..K (λ₀ = 0 skipped). A clean sampling gives a few per
# cent; parts touching closer than the sampling spacing (a foot on the other knee, a folded
# knee) are glued by the point neighbourhoods into a handle and raise some eigenvalues by tens of
# per cent. Prints one JSON line per mesh on stdout, after a provenance line.
#
#   usage: xtask/scripts/clouds/spectra.sh MESH.off [MESH.off ...]
#   env:   ADJMAP  adjmap binary (default ${CARGO_TARGET_DIR:-<repo>/target}/release/adjmap)
#          K       eigenvalues compared (default 20)
#   needs: python3 (standard library), the adjmap release binary
#   cost:  two bases per mesh, about 1 s each at 5k vertices
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
adjmap="${ADJMAP:-${CARGO_TARGET_DIR:-$repo/target}/release/adjmap}"
k="${K:-20}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
. "$here/../lib/provenance.sh"
provenance_git "$repo"
printf '{"provenance": {"commit": "%s", "git_dirty": %s, "date": "%s", "load": "%s", "command": "xtask/scripts/clouds/spectra.sh %s", "k": %s}}\n' \
  "$commit" "$dirty" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(cut -d' ' -f1-3 /proc/loadavg)" "$*" "$k"
for mesh in "$@"; do
  cloud="$work/$(basename "${mesh%.*}").xyz"
  python3 - "$mesh" "$cloud" <<'PY'
import sys
# vertices of an OFF file (header "OFF" on its own line or followed by the counts), file order
tok = [l.split('#')[0].split() for l in open(sys.argv[1])]
tok = [t for t in tok if t]
head = tok[0]
if head[0] != 'OFF':
    sys.exit(f"{sys.argv[1]}: not an OFF file")
counts = head[1:] if len(head) > 1 else tok[1]
first = 1 if len(head) > 1 else 2
nv = int(counts[0])
with open(sys.argv[2], 'w') as out:
    for t in tok[first:first + nv]:
        out.write(' '.join(t[:3]) + '\n')
PY
  m="$("$adjmap" --json --no-cache -q basis "$mesh" -k $((k + 1)))"
  c="$("$adjmap" --json --no-cache -q basis "$cloud" -k $((k + 1)))"
  python3 - "$mesh" "$m" "$c" <<'PY'
import json, sys
name, m, c = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3])
a, b = m["eigenvalues"][1:], c["eigenvalues"][1:]
dev = [y / x - 1.0 for x, y in zip(a, b)]
print(json.dumps({"file": name.split("data/")[-1], "mesh_eigenvalues": a, "cloud_eigenvalues": b,
                  "max_abs_deviation": max(abs(d) for d in dev),
                  "mean_abs_deviation": sum(abs(d) for d in dev) / len(dev)}))
PY
done
