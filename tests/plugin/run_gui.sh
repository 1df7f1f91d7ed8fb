#!/usr/bin/env bash
# The plugin in the ParaView GUI under Xvfb: it loads, Match Interface applies from a startup
# script, and a screenshot is saved; then the "Hex Mesh" toolbar's action is pressed with two
# sources selected and with one. Fails unless the screenshot is a real picture, the output has
# the CLI's number of hexes, and every toolbar expectation holds.
# Usage: run_gui.sh PARAVIEW PVPYTHON PLUGIN HEXMATCH RESOURCES WORK
set -euo pipefail
paraview=$1 pvpython=$2 plugin=$3 hexmatch=$4 resources=$5 work=$6
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
"$hexmatch" convert "$resources/plate-21x24.msh" "$work/a.vtu" >/dev/null
"$hexmatch" convert "$resources/stiffener-29x30.msh" "$work/b.vtu" >/dev/null
"$hexmatch" match "$work/a.vtu" "$work/b.vtu" -o "$work/cli.vtu" --modify a \
  --report "$work/cli.json" -q
want=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['after']['elements'])" \
  "$work/cli.json")
export HEXMATCH_PLUGIN=$plugin HEXMATCH_A=$work/a.vtu HEXMATCH_B=$work/b.vtu
export HEXMATCH_SCREENSHOT=$work/gui.png
# A display of our own unless one is given (CI starts Xvfb and sets DISPLAY).
run=("$paraview" --script="$here/test_gui.py" --exit)
if [ -z "${DISPLAY:-}" ]; then
  run=(xvfb-run -a -s "-screen 0 1280x1024x24" "${run[@]}")
fi
timeout 600 "${run[@]}" >"$work/paraview.log" 2>&1 || {
  echo "paraview failed:"; cat "$work/paraview.log"; exit 1; }
if [ ! -s "$HEXMATCH_SCREENSHOT" ]; then
  echo "no screenshot at $HEXMATCH_SCREENSHOT"; cat "$work/paraview.log"; exit 1
fi
"$pvpython" "$here/check_screenshot.py" "$HEXMATCH_SCREENSHOT" "$want"

# The toolbar's action, pressed through ParaView's Qt.
export HEXMATCH_RESULT=$work/toolbar.txt HEXMATCH_WANT=$want
run=("$paraview" --script="$here/test_gui_toolbar.py" --exit)
if [ -z "${DISPLAY:-}" ]; then
  run=(xvfb-run -a -s "-screen 0 1280x1024x24" "${run[@]}")
fi
timeout 600 "${run[@]}" >"$work/toolbar.log" 2>&1 || {
  echo "paraview failed:"; cat "$work/toolbar.log"; exit 1; }
cat "$HEXMATCH_RESULT" 2>/dev/null || true
if ! grep -q '^done$' "$HEXMATCH_RESULT" 2>/dev/null || grep -q '^FAIL' "$HEXMATCH_RESULT"; then
  echo "the toolbar test failed or did not finish:"; cat "$work/toolbar.log"; exit 1
fi
