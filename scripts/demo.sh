#!/usr/bin/env bash
# The main job on the bundled examples: match the paper's Section 5.2 interface (the 21x24 corner
# plate against the 29x30 stiffener face, only the plate changing) and print the report; then
# show both sides of Section 5.1 (paved vs mapped), which hexmatch cannot match yet.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
hexmatch=${HEXMATCH:-$here/build/libhexdual/tools/hexmatch/hexmatch}
out=${DEMO_OUT:-$here/build/demo}
mkdir -p "$out"
echo "=== Section 5.2: plate-21x24 (A) against stiffener-29x30 (B), --modify a"
"$hexmatch" match "$here/resources/plate-21x24.msh" "$here/resources/stiffener-29x30.msh" \
  -o "$out/plate-stiffener.vtu" --modify a --report "$out/plate-stiffener.json"
echo "    wrote $out/plate-stiffener.vtu (open it in ParaView, colour by 'block')"
echo "    and $out/plate-stiffener.json"
echo
echo "=== Section 5.1: paved-a (A) against mapped-b (B): not matched yet (paved interfaces)"
"$hexmatch" info "$here/resources/paved-a.msh" | sed -n '1,7p'
"$hexmatch" info "$here/resources/mapped-b.msh" | sed -n '1,7p'
