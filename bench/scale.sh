#!/usr/bin/env bash
# Scale run (issue #6): assemblies of about 10k, 100k and 1M hexes made with Gmsh — a cube of
# n^3 hexes under a slab whose n' x n' face (n' = 0.7 n) does not match the cube's n x n top —
# matched with `hexmatch match`, with the time and peak memory of each.
#   bench/scale.sh [BUILD_DIR] [SIZES...]      sizes are n (default: 20 44 95)
# Matching works on the hexes near the interface (depth + 3 layers), so its cost should follow
# the interface (n^2) while reading and writing follow the volume (n^3).
set -euo pipefail
build=${1:-build}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(20 44 95)
hexmatch="$build/libhexdual/tools/hexmatch/hexmatch"
work=${SCALE_WORK:-/tmp/hexmatch-scale}
mkdir -p "$work"

block_geo() { # file n layers z0 height tag
  cat > "$1" <<GEO
SetFactory("Built-in");
Point(1) = {0, 0, $4}; Point(2) = {1, 0, $4}; Point(3) = {1, 1, $4}; Point(4) = {0, 1, $4};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Transfinite Curve {1, 2, 3, 4} = $2 + 1;
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Surface {1};
Recombine Surface {1};
out[] = Extrude {0, 0, $5} { Surface{1}; Layers{$3}; Recombine; };
Physical Volume("$6", 1) = {out[1]};
Physical Surface("$6_face_z$4", 1) = {1};
Physical Surface("$6_far_face", 2) = {out[0]};
Physical Surface("$6_side_y0", 3) = {out[2]};
Physical Surface("$6_side_x1", 4) = {out[3]};
Physical Surface("$6_side_y1", 5) = {out[4]};
Physical Surface("$6_side_x0", 6) = {out[5]};
GEO
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(free -g | awk '/Mem:/{print $2}') GB"
printf "%9s %9s %11s %8s %8s %8s %8s %9s %8s\n" hexes interface "after" read_s match_s write_s total_s peak_MB match/rw
for n in "${sizes[@]}"; do
  m=$(( (7 * n + 5) / 10 ))
  half=$(( (m + 1) / 2 ))
  a="$work/cube-$n.vtu" b="$work/slab-$m.vtu"
  if [ ! -f "$a" ] || [ ! -f "$b" ]; then
    block_geo "$work/cube-$n.geo" "$n" "$n" 0 -1 cube
    block_geo "$work/slab-$m.geo" "$m" "$half" 0 0.5 slab
    gmsh -3 "$work/cube-$n.geo" -o "$work/cube-$n.msh" -v 1 >/dev/null
    gmsh -3 "$work/slab-$m.geo" -o "$work/slab-$m.msh" -v 1 >/dev/null
    "$hexmatch" convert "$work/cube-$n.msh" "$a" >/dev/null 2>&1
    "$hexmatch" convert "$work/slab-$m.msh" "$b" >/dev/null 2>&1
  fi
  out="$work/matched-$n.vtu" rep="$work/report-$n.json"
  /usr/bin/time -f "%M" -o "$work/time-$n" "$hexmatch" match "$a" "$b" -o "$out" \
    --modify b --surface-a cube_face_z0 --surface-b slab_face_z0 --report "$rep" -q
  python3 - "$rep" "$(cat "$work/time-$n")" "$n" "$m" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
peak_mb = int(sys.argv[2]) / 1024
s = r["seconds_by_step"]
before = r["before"]["elements"]
after = r["after"]["elements"]
rw = s["read"] + s["write"]
print("%9d %4sx%-4s %11d %8.2f %8.2f %8.2f %8.2f %9.0f %8.2f" % (
    before, sys.argv[3], sys.argv[4], after, s["read"], s["match"], s["write"], r["seconds"],
    peak_mb, s["match"] / rw))
PY
done
