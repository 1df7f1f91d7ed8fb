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
# Runs "${run[@]}" into log $1; a failure to open the X display ("bad X server connection",
# seen now and then on a loaded machine, see figures.sh) is tried again, twice at most.
run_logged() {
  for attempt in 1 2 3; do
    if timeout 600 "${run[@]}" >"$1" 2>&1; then
      return 0
    fi
    if [ "$attempt" -lt 3 ] && grep -q "bad X server connection" "$1"; then
      echo "attempt $attempt: paraview could not open the X display; again"
      continue
    fi
    echo "paraview failed:"; cat "$1"; exit 1
  done
}
run_logged "$work/paraview.log"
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
run_logged "$work/toolbar.log"
cat "$HEXMATCH_RESULT" 2>/dev/null || true
if ! grep -q '^done$' "$HEXMATCH_RESULT" 2>/dev/null || grep -q '^FAIL' "$HEXMATCH_RESULT"; then
  echo "the toolbar test failed or did not finish:"; cat "$work/toolbar.log"; exit 1
fi
