#!/usr/bin/env bash
# Robustness run (issue #4, "curved interfaces"): the paved patch of a cylinder of
# resources/shell-paved-a.geo, made with Gmsh at other element sizes, against the mapped shell
# sector of resources/shell-b.geo (17 x 13 quads on r = 2), each pair matched by `hexmatch match`
# with every option at its default. Prints, per size, the interface quads, the beta used (0.1 h,
# or the two surfaces' sags where that is more and 0.1 h is too tight), the outcome (the minimum
# scaled Jacobian, or the chords left unpaired), the number of attempts and the time.
#   bench/curved.sh [BUILD_DIR] [-- extra hexmatch match options]
# CURVED_SIZES (space-separated) gives other element sizes than the default ones.
# shellcheck source=bench/args.sh
. "$(dirname "$0")/args.sh"
work=${CURVED_WORK:-/tmp/hexmatch-curved}
mkdir -p "$work"
read -r -a sizes <<<"${CURVED_SIZES:-0.25 0.3 0.35 0.4 0.5 0.6}"
for s in "${sizes[@]}"; do
  [ -f "$work/shell-paved-$s.msh" ] && continue
  sed "s/DefineNumber\[0.5,/DefineNumber[$s,/" "$here/resources/shell-paved-a.geo" \
    >"$work/shell-paved-$s.geo"
  gmsh -3 -format msh41 -o "$work/shell-paved-$s.msh" "$work/shell-paved-$s.geo" -v 1 >/dev/null
done
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); options: ${*:-(defaults)}"
printf "%-6s %9s %7s  %-28s %8s %7s\n" size "quads A/B" beta outcome attempts seconds
for s in "${sizes[@]}"; do
  rep="$work/report-$s.json"
  rm -f "$rep"
  "$hexmatch" match "$work/shell-paved-$s.msh" "$here/resources/shell-b.msh" -o "$work/out.vtu" \
    --report "$rep" -q "$@" >/dev/null 2>&1 || true
  python3 - "$rep" "$s" <<'PY'
import json, sys
rep, s = sys.argv[1], sys.argv[2]
r = json.load(open(rep))
# A is extruded in 8 layers, so its interface has a layer's hexes; B's is 17 x 13.
quads = "%d/%d" % (r["before"]["elements_a"] // 8, 17 * 13)
if r["conforming"]:
    outcome = "matched, min SJ %.3f" % r["after"]["min_scaled_jacobian"]
else:
    outcome = "not matched: %d chord(s)" % len(r["unmatched"])
print("%-6s %9s %7.4f  %-28s %8d %7.1f" % (s, quads, r["tolerances"]["beta"], outcome,
                                           len(r.get("attempts", [])), r["seconds"]))
PY
done
