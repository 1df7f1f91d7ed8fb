# Sourced by the robustness scripts (paved.sh, paved-paved.sh, curved.sh): their common
# arguments, [BUILD_DIR] [-- extra hexmatch match options]. Sets `build`, `here` (the source
# tree) and `hexmatch`, and leaves the extra options as the positional parameters.
set -euo pipefail
build=${1:-build}
shift || true
[ "${1:-}" = "--" ] && shift
here=$(cd "$(dirname "$0")/.." && pwd)
hexmatch="$build/libhexdual/tools/hexmatch/hexmatch"
