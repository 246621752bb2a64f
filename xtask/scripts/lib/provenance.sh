# Sourced by the benchmark scripts: `provenance_git REPO` sets `commit` (short hash of HEAD,
# or "unknown") and `dirty` (true / false: uncommitted changes in REPO), the fields every
# script's first JSON line carries.
provenance_git() {
  commit="$(git -C "$1" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  dirty="$(git -C "$1" status --porcelain 2>/dev/null | grep -q . && echo true || echo false)"
}
