#!/usr/bin/env bash
# The main job on the bundled examples: match the paper's Section 5.2 interface (the 21x24 corner
# plate against the 29x30 stiffener face, only the plate changing) and print the report; then
# Section 5.1 (the paved sweep against the mapped block) twice: with the defaults, which match it
# on the fourth attempt (only the paved side changing, through its 8 layers), and with a looser
# pairing (--gamma 1) and --depth 6, which match it at once.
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
echo "=== Section 5.1: paved-a (A) against mapped-b (B), the defaults"
echo "    (no attempt within 2 or 4 layers matches: see the 'attempts' line)"
"$hexmatch" match "$here/resources/paved-a.msh" "$here/resources/mapped-b.msh" \
  -o "$out/paved-mapped-defaults.vtu" --report "$out/paved-mapped-defaults.json"
echo "    wrote $out/paved-mapped-defaults.vtu and $out/paved-mapped-defaults.json"
echo
echo "=== Section 5.1 again, --modify a --depth 6 --gamma 1 (a looser pairing: one attempt)"
"$hexmatch" match "$here/resources/paved-a.msh" "$here/resources/mapped-b.msh" \
  -o "$out/paved-mapped.vtu" --modify a --depth 6 --gamma 1 --report "$out/paved-mapped.json"
echo "    wrote $out/paved-mapped.vtu and $out/paved-mapped.json"
