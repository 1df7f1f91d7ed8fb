#!/usr/bin/env bash
# The main job on the bundled examples: match the paper's Section 5.2 interface (the 21x24 corner
# plate against the 29x30 stiffener face, only the plate changing) and print the report; then
# Section 5.1 (the paved sweep against the mapped block), which needs the changes to reach
# through the paved block (--depth 6) and a looser pairing (--gamma 1).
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
echo "=== Section 5.1: paved-a (A) against mapped-b (B), --modify a --depth 6 --gamma 1"
"$hexmatch" match "$here/resources/paved-a.msh" "$here/resources/mapped-b.msh" \
  -o "$out/paved-mapped.vtu" --modify a --depth 6 --gamma 1 --report "$out/paved-mapped.json"
echo "    wrote $out/paved-mapped.vtu and $out/paved-mapped.json"
echo "    (at the default --depth 2 the paved pair is not matched yet: hexmatch exits 3 and"
echo "    lists the chords whose local extraction would invert hexes)"
