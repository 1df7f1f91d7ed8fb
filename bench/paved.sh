#!/usr/bin/env bash
# Robustness run (issue #4, "paved/mapped mixes"): Section 5.1's paved block against the mapped
# one, made with Gmsh from resources/paved-a.geo and resources/mapped-b.geo at other densities
# (paved element sizes x mapped quads per side), each pair matched by `hexmatch match` with
# every option at its default. Prints, per pair, the interface quads, the outcome (the minimum
# scaled Jacobian, or the chords left unpaired), the attempts and the time (per attempt: sides,
# dN depth, gX a gamma given or relaxed, nfd without repeating fruitless dices).
#   bench/paved.sh [BUILD_DIR] [-- extra hexmatch match options]
# PAVED_SIZES and PAVED_QUADS (space-separated) give other densities than the table's, e.g.
#   PAVED_SIZES="1.2 0.9 0.75 0.5" PAVED_QUADS="8 18 25" bench/paved.sh
# shellcheck source=bench/args.sh
. "$(dirname "$0")/args.sh"
work=${PAVED_WORK:-/tmp/hexmatch-paved}
mkdir -p "$work"
read -r -a sizes <<<"${PAVED_SIZES:-1.0 0.85 0.7 0.6}"
read -r -a quads <<<"${PAVED_QUADS:-10 12 15 20}"
for s in "${sizes[@]}"; do
  [ -f "$work/paved-$s.msh" ] && continue
  sed "s/DefineNumber\[0.7,/DefineNumber[$s,/" "$here/resources/paved-a.geo" >"$work/paved-$s.geo"
  gmsh -3 -format msh41 -o "$work/paved-$s.msh" "$work/paved-$s.geo" -v 1 >/dev/null
done
for n in "${quads[@]}"; do
  [ -f "$work/mapped-$n.msh" ] && continue
  sed "s/DefineNumber\[15,/DefineNumber[$n,/" "$here/resources/mapped-b.geo" >"$work/mapped-$n.geo"
  gmsh -3 -format msh41 -o "$work/mapped-$n.msh" "$work/mapped-$n.geo" -v 1 >/dev/null
done
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); options: ${*:-(defaults)}"
printf "%-7s %-7s %13s  %-28s %7s  %s\n" paved mapped "quads A/B" outcome seconds attempts
for s in "${sizes[@]}"; do
  for n in "${quads[@]}"; do
    rep="$work/report-$s-$n.json"
    rm -f "$rep"
    "$hexmatch" match "$work/paved-$s.msh" "$work/mapped-$n.msh" -o "$work/out.vtu" \
      --report "$rep" -q "$@" >/dev/null 2>&1 || true
    python3 - "$rep" "$s" "$n" "$work/paved-$s.msh" "$here/bench" <<'PY'
import json, sys
sys.dont_write_bytecode = True
sys.path.insert(0, sys.argv[-1])
import attempts as bench
rep, s, n = sys.argv[1], sys.argv[2], sys.argv[3]
r = json.load(open(rep))
# The interface quads before matching: A is swept in 8 layers, so its face has a layer's hexes.
quads_a = r["before"]["elements_a"] // 8
quads_b = int(n) * int(n)
outcome, tries = bench.outcome(r), bench.attempts(r)
print("%-7s %-7s %6d/%-6d  %-28s %7.1f  %s" % (s, n + "x" + n, quads_a, quads_b, outcome,
                                              r["seconds"], tries))
PY
  done
done
