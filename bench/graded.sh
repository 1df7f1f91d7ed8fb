#!/usr/bin/env bash
# Robustness run (issue #4, "graded spacing" and "exactly |chords_B - chords_A| insertions per
# chord family on mapped-vs-mapped interfaces"): a graded plate below z = 0, made with Gmsh from
# resources/plate-graded-21x24.geo at other counts, layers and growth rates, against a uniform
# plate above it, each pair matched by `hexmatch match` with --modify a, b and both (the rest at
# the defaults). Prints, per pair and mode, the outcome, the chords inserted or extracted (a
# mapped pair needs exactly the difference of the counts), the attempts and the time.
#   bench/graded.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")/.." && pwd)
hexmatch="$build/libhexdual/tools/hexmatch/hexmatch"
work=${GRADED_WORK:-/tmp/hexmatch-graded}
mkdir -p "$work"
# A: quads along x, along y, layers, growth per quad along x; B: quads along x, along y, layers.
pairs=("15 18 4 1.05  30 26 6" "21 24 8 1.08  29 30 6" "30 20 4 1.0  20 30 4"
       "12 12 6 1.1  25 25 3" "40 40 4 1.03  28 33 6" "18 30 3 1.12  18 30 5")
plate() { # NAME NX NY LAYERS GROWTH DIRECTION(-1 below z = 0, 1 above)
  sed -e "s/DefineNumber\[21,/DefineNumber[$2,/; s/DefineNumber\[24,/DefineNumber[$3,/" \
      -e "s/DefineNumber\[4, Name \"Parameters\/layers\"\]/DefineNumber[$4, Name \"Parameters\/layers\"]/" \
      -e "s/Progression 1.08/Progression $5/; s/Progression 1 \/ 1.08/Progression 1 \/ $5/" \
      -e "s/Extrude {0, 0, -4}/Extrude {0, 0, $((4 * $6))}/" \
      "$here/resources/plate-graded-21x24.geo" >"$work/$1.geo"
  [ -f "$work/$1.msh" ] || gmsh -3 -format msh41 -o "$work/$1.msh" "$work/$1.geo" -v 1 >/dev/null
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
printf "%-22s %-18s %-6s %-24s %6s %5s %8s %7s\n" "A (graded)" "B (uniform)" modify outcome chords need attempts seconds
for p in "${pairs[@]}"; do
  read -r nxa nya la g nxb nyb lb <<<"$p"
  a="a-$nxa-$nya-$la-$g" b="b-$nxb-$nyb-$lb"
  plate "$a" "$nxa" "$nya" "$la" "$g" -1
  plate "$b" "$nxb" "$nyb" "$lb" 1.0 1
  for m in a b both; do
    rep="$work/report-$a-$b-$m.json"
    rm -f "$rep"
    "$hexmatch" match "$work/$a.msh" "$work/$b.msh" -o "$work/out.vtu" --modify "$m" \
      --report "$rep" -q >/dev/null 2>&1 || true
    python3 - "$rep" "$nxa x $nya x $la, $g" "$nxb x $nyb x $lb" "$m" \
      "$(( (nxa > nxb ? nxa - nxb : nxb - nxa) + (nya > nyb ? nya - nyb : nyb - nya) ))" <<'PY'
import json, sys
rep, a, b, m, need = sys.argv[1:6]
r = json.load(open(rep))
i = r["interface"]
chords = sum(i[k] for k in ("chords_inserted_a", "chords_extracted_a", "chords_inserted_b",
                            "chords_extracted_b"))
outcome = ("matched, min SJ %.3f" % r["after"]["min_scaled_jacobian"] if r["conforming"]
           else "not matched: %d chord(s)" % len(r["unmatched"]))
print("%-22s %-18s %-6s %-24s %6d %5s %8d %7.2f" % (a, b, m, outcome, chords, need,
                                                  len(r.get("attempts", [])), r["seconds"]))
PY
  done
done
