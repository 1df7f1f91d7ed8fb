#!/usr/bin/env bash
# The main job on the bundled examples. Until `hexmatch match` exists this inspects both sides
# of each example interface: the paper's Section 5.1 (paved vs mapped) and 5.2 (21x24 vs 29x30).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
hexmatch=${HEXMATCH:-$here/build/libhexdual/tools/hexmatch/hexmatch}
for pair in "paved-a mapped-b" "plate-21x24 stiffener-29x30"; do
  set -- $pair
  echo "=== interface: $1 (A) against $2 (B)"
  "$hexmatch" info "$here/resources/$1.msh"
  "$hexmatch" info "$here/resources/$2.msh"
done
