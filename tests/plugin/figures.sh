#!/usr/bin/env bash
# The README's pictures still render: plugin/figures.py (pvbatch) writes every expected PNG, each
# a real picture. Usage: figures.sh PVBATCH PLUGIN HEXMATCH RESOURCES WORK
set -euo pipefail
pvbatch=$1 plugin=$2 hexmatch=$3 resources=$4 work=$5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
run=("$pvbatch" "$here/../../plugin/figures.py" "$plugin" "$hexmatch" "$resources" "$work")
if [ -z "${DISPLAY:-}" ]; then
  run=(xvfb-run -a -s "-screen 0 1280x1024x24" "${run[@]}")
fi
# pvbatch now and then fails to open the X display at its first render view ("bad X server
# connection", about one run in five on a loaded 2-core machine, with a long-running Xvfb or
# xvfb-run's own); that, and only that, is tried again.
for attempt in 1 2 3; do
  if timeout 600 "${run[@]}" >"$work/figures.log" 2>&1; then
    break
  fi
  if [ "$attempt" -lt 3 ] && grep -q "bad X server connection" "$work/figures.log"; then
    echo "attempt $attempt: pvbatch could not open the X display; again"
    continue
  fi
  cat "$work/figures.log"
  exit 1
done
for f in plate-stiffener-{before,after,sheets} deep-plate-stiffener-{before,after,sheets} \
         paved-mapped-{before,after,sheets}; do
  png=$work/$f.png
  [ -s "$png" ] || { echo "missing $png"; cat "$work/figures.log"; exit 1; }
  [ "$(head -c 4 "$png" | tail -c 3)" = PNG ] || { echo "$png is not a PNG"; exit 1; }
  size=$(stat -c %s "$png")
  [ "$size" -gt 20000 ] || { echo "$png is only $size bytes: an empty view?"; exit 1; }
done
echo "figures: all 9 rendered"
