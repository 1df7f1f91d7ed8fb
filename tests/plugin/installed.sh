#!/usr/bin/env bash
# `cmake --install` puts HexMatch.so where ParaView loads it: installed into a scratch prefix,
# the plugin loads through PV_PLUGIN_PATH (as the README says) and its filters match a pair.
# Usage: installed.sh BUILD_DIR PVPYTHON HEXMATCH RESOURCES WORK
set -euo pipefail
build=$1 pvpython=$2 hexmatch=$3 resources=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
dir=$(dirname "$(find "$work/prefix" -name HexMatch.so | head -1)")
[ -f "$dir/HexMatch.so" ] || { echo "cmake --install did not install HexMatch.so"; exit 1; }
case "$dir" in
  */paraview-*/plugins/HexMatch) ;;
  *) echo "HexMatch.so installed in $dir, not in <libdir>/paraview-X.Y/plugins/HexMatch"; exit 1 ;;
esac
"$hexmatch" convert "$resources/plate-21x24.msh" "$work/a.vtu" >/dev/null
"$hexmatch" convert "$resources/stiffener-29x30.msh" "$work/b.vtu" >/dev/null
cat >"$work/load.py" <<'PY'
import sys
from paraview import simple, servermanager
# No LoadPlugin: PV_PLUGIN_PATH alone must bring the filters in.
assert hasattr(simple, "MatchInterface"), "MatchInterface is not there: the plugin did not load"
f = simple.MatchInterface(InputA=simple.XMLUnstructuredGridReader(FileName=[sys.argv[1]]),
                          InputB=simple.XMLUnstructuredGridReader(FileName=[sys.argv[2]]),
                          Modify="A")
f.UpdatePipeline()
n = servermanager.Fetch(f).GetNumberOfCells()
assert n > 0, "the installed plugin matched nothing"
print("installed plugin: %d hexes" % n)
PY
PV_PLUGIN_PATH="$dir" "$pvpython" --force-offscreen-rendering "$work/load.py" "$work/a.vtu" \
  "$work/b.vtu"
