# Shared by scripts/run and scripts/test: install missing Debian packages, configure, build.
# Quiet when everything is already there; prints what it does otherwise.
set -euo pipefail
MTP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
MTP_PRESET="${MTP_PRESET:-release}"
MTP_BUILD_DIR="$MTP_ROOT/build/$MTP_PRESET"

mtp_install_packages() {
  local missing=() p
  while read -r p; do
    [[ -z "$p" || "$p" == \#* ]] && continue
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done < "$MTP_ROOT/packaging/debian-packages.txt"
  [[ ${#missing[@]} -eq 0 ]] && return 0
  echo "Installing Debian packages: ${missing[*]}"
  local sudo=""
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "error: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  local log; log="$(mktemp)"
  if ! { $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"; } >"$log" 2>&1; then
    tail -n 40 "$log" >&2; echo "error: apt-get failed (log: $log)" >&2; exit 1
  fi
  rm -f "$log"
}

# Reads ninja's output and prints "  [n/N] built" lines at every 5 % step and at the end.
mtp_progress() {
  awk 'match($0, /^\[([0-9]+)\/([0-9]+)\]/) {
         split(substr($0, 2, RLENGTH - 2), a, "/"); n = a[1] + 0; t = a[2] + 0
         if (t > 0 && (n == t || int(20 * n / t) > last)) { last = int(20 * n / t); printf "  [%d/%d] built\n", n, t; fflush() }
       }'
}

mtp_build() {
  set -o pipefail
  export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
  # Relative paths in the cache key: git worktrees of the project share one cache.
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$MTP_ROOT}"
  ccache --max-size=5G >/dev/null 2>&1 || true
  cd "$MTP_ROOT"
  if [[ ! -f "$MTP_BUILD_DIR/build.ninja" ]]; then
    cmake --preset "$MTP_PRESET" >"$MTP_ROOT/build/configure-$MTP_PRESET.log" 2>&1 || {
      cat "$MTP_ROOT/build/configure-$MTP_PRESET.log" >&2; exit 1; }
  fi
  local log="$MTP_ROOT/build/build-$MTP_PRESET.log"
  [[ -f "$MTP_BUILD_DIR/.built-once" ]] ||
    echo "Building MTP Workbench ($MTP_PRESET; the first build takes 20-40 minutes on 2 cores; log: $log)..."
  # The full log goes to $log; the terminal gets ninja's step counter every 5 % (and the last step).
  if ! cmake --build --preset "$MTP_PRESET" -- -j"$(nproc)" 2>&1 | tee "$log" | mtp_progress; then
    grep -E -B2 -A12 'error|FAILED' "$log" | head -n 80 >&2 || tail -n 60 "$log" >&2
    echo "error: build failed (full log: $log)" >&2; exit 1
  fi
  touch "$MTP_BUILD_DIR/.built-once"
}
mkdir -p "$MTP_ROOT/build"
