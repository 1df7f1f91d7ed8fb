#!/usr/bin/env bash
# Robustness run (issue #4, "paved/mapped mixes"): two independently paved faces. A is Section
# 5.1's paved block (resources/paved-a.geo), B the same face swept up from z = 4
# (resources/paved-fine-b.geo), each at its own element size, both 8 layers deep; each pair is
# matched by `hexmatch match` with every option at its default. Prints, per pair, the chords
# of each face, the outcome (the minimum scaled Jacobian, or the chords left unpaired), the
# time and the attempts (sides, dN depth, gX a gamma relaxed, nfd without repeating fruitless
# dices; then the result or the chords left).
#   bench/paved-paved.sh [BUILD_DIR] [-- extra hexmatch match options]
# PAVED_PAIRS (space-separated A:B sizes) gives other pairs than the table's, e.g.
#   PAVED_PAIRS="0.75:0.65 0.9:0.8" bench/paved-paved.sh
# shellcheck source=bench/args.sh
. "$(dirname "$0")/args.sh"
work=${PAVED_WORK:-/tmp/hexmatch-paved}
mkdir -p "$work"
read -r -a pairs <<<"${PAVED_PAIRS:-0.7:1.0 0.7:0.85 0.7:0.6 1.0:0.85 1.0:0.6 0.85:0.6}"
mesh() { # mesh SIDE SIZE: the paved block of that side, made once
  local side=$1 s=$2 geo from
  if [ "$side" = a ]; then geo=paved-$s; from="$here/resources/paved-a.geo"; else
    geo=paved-up-$s; from="$here/resources/paved-fine-b.geo"; fi
  if [ ! -f "$work/$geo.msh" ]; then
    sed "s/^size = DefineNumber\[[0-9.]*,/size = DefineNumber[$s,/" "$from" >"$work/$geo.geo"
    gmsh -3 -format msh41 -o "$work/$geo.msh" "$work/$geo.geo" -v 1 >/dev/null
  fi
  echo "$work/$geo.msh"
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); options: ${*:-(defaults)}"
printf "%-5s %-5s %9s  %-28s %7s  %s\n" A B "chords" outcome seconds attempts
for p in "${pairs[@]}"; do
  sa=${p%%:*} sb=${p##*:}
  a=$(mesh a "$sa") b=$(mesh b "$sb")
  rep="$work/report-paved-$sa-$sb.json"
  rm -f "$rep"
  "$hexmatch" match "$a" "$b" -o "$work/out.vtu" --report "$rep" -q "$@" >/dev/null 2>&1 || true
  python3 - "$rep" "$sa" "$sb" "$here/bench" <<'PY'
import json, sys
sys.dont_write_bytecode = True
sys.path.insert(0, sys.argv[-1])
import attempts as bench
rep, sa, sb = sys.argv[1], sys.argv[2], sys.argv[3]
r = json.load(open(rep))
outcome, tries = bench.outcome(r), bench.attempts(r)
chords = "%d/%d" % (r["interface"]["chords_a"], r["interface"]["chords_b"])
print("%-5s %-5s %9s  %-28s %7.1f  %s" % (sa, sb, chords, outcome, r["seconds"], tries))
PY
done
