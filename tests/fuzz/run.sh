#!/usr/bin/env bash
# Runs every libFuzzer target of the fuzzing build for a bounded time (issue #6).
#   tests/fuzz/run.sh BUILD_DIR [SECONDS]     (default: the smoke run)
# The smoke run (what `make test` does) has a fixed seed and a fixed number of runs per target
# (about 30 s each on a 2-core VM). It is not quite repeatable: libFuzzer also mutates with the
# bytes its targets compare, and those include addresses and the scratch file's name (the
# process id), so another machine may reach an input this one did not (CI found the Exodus
# int64_status crash so). With SECONDS, each target fuzzes that long with a random seed.
# Each target first replays its regression inputs (tests/fuzz/regressions/TARGET/, every crash
# found so far), then fuzzes from seeds made from small meshes and the examples in resources/.
# A crash, sanitizer report, leak or timeout fails the run; the input is left in
# BUILD_DIR/fuzz-artifacts/ — copy it to tests/fuzz/regressions/TARGET/ when you fix the bug.
set -euo pipefail
build=${1:?usage: tests/fuzz/run.sh BUILD_DIR [SECONDS]}
seconds=${2:-}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work="$build/fuzz-work"
artifacts="$build/fuzz-artifacts"
mkdir -p "$work" "$artifacts"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$root/tests/lsan.supp:print_suppressions=0

# Seeds: a tiny grid in every format (small inputs mutate fast), and the examples' .msh/.vtk.
seeds="$work/seeds"
if [ ! -d "$seeds" ]; then
  mkdir -p "$seeds"/{vtk,vtu,msh,exo,match}
  python3 - "$seeds/vtk/grid.vtk" <<'PY'
import sys
n = 2
pts = [(i, j, k) for k in range(n + 1) for j in range(n + 1) for i in range(n + 1)]
idx = lambda i, j, k: i + (n + 1) * (j + (n + 1) * k)
cells = [[idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k),
          idx(i, j, k + 1), idx(i + 1, j, k + 1), idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)]
         for k in range(n) for j in range(n) for i in range(n)]
with open(sys.argv[1], "w") as f:
    f.write("# vtk DataFile Version 3.0\nseed\nASCII\nDATASET UNSTRUCTURED_GRID\n")
    f.write("POINTS %d double\n" % len(pts))
    f.writelines("%d %d %d\n" % p for p in pts)
    f.write("CELLS %d %d\n" % (len(cells), 9 * len(cells)))
    f.writelines("8 " + " ".join(map(str, c)) + "\n" for c in cells)
    f.write("CELL_TYPES %d\n" % len(cells))
    f.writelines("12\n" for _ in cells)
PY
  for ext in vtu msh exo; do
    "$build/libhexdual/tools/hexmatch/hexmatch" convert "$seeds/vtk/grid.vtk" "$seeds/$ext/grid.$ext" >/dev/null
  done
  cp "$root/resources/plate-21x24.msh" "$root/resources/mapped-b.msh" "$seeds/msh/"
  cp "$root/resources/paved-a.vtk" "$seeds/vtk/"
  head -c 64 /dev/urandom > "$seeds/match/random"
fi

# The layouts VTK's writer makes, besides hexdual's own: ASCII and inline base64, plain and
# compressed, big-endian (seeds kept in tests/fuzz/seeds/vtu_vtk/).
if [ ! -d "$seeds/vtu_vtk" ]; then
  cp -r "$seeds/vtu" "$seeds/vtu_vtk"
  cp "$here"/seeds/vtu_vtk/* "$seeds/vtu_vtk/"
fi

# .msh in the layouts hexdual does not write itself: MSH 2.2 binary, and ASCII with parametric
# nodes in 2.2 and 4.1 (seeds kept in tests/fuzz/seeds/msh/).
for f in "$here"/seeds/msh/*; do
  [ -e "$seeds/msh/$(basename "$f")" ] || cp "$f" "$seeds/msh/"
done

status=0
failed=()
# fuzz_vtu and fuzz_vtu_vtk are the same .vtu reader, from hexdual's own layout and from the
# layouts VTK writes (ASCII, base64, big-endian, other compressors) respectively.
declare -A smoke_runs=([vtk]=50000 [vtu]=50000 [vtu_vtk]=50000 [msh]=40000 [exo]=25000 [match]=250)
targets=(vtk vtu vtu_vtk msh exo match)
for target in "${targets[@]}"; do
  exe="$build/tests/fuzz/fuzz_$target"
  regressions="$here/regressions/$target"
  if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
    echo "fuzz_$target: replaying $(ls "$regressions" | wc -l) regression input(s)"
    if ! "$exe" "$regressions"/* > "$work/$target-regressions.log" 2>&1; then
      echo "fuzz_$target: a regression input fails again; see $work/$target-regressions.log" >&2
      failed+=("$target-regressions")
      status=1
      continue
    fi
  fi
  corpus="$work/corpus-$target"
  mkdir -p "$corpus"
  if [ -n "$seconds" ]; then
    budget=(-max_total_time="$seconds")
    echo "fuzz_$target: fuzzing for $seconds s"
  else
    rm -rf "$corpus" && mkdir -p "$corpus"
    budget=(-seed=1 -runs="${smoke_runs[$target]}")
    echo "fuzz_$target: smoke run, ${smoke_runs[$target]} inputs from seed 1"
  fi
  if "$exe" "$corpus" "$seeds/$target" "${budget[@]}" -timeout=20 \
       -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix="$artifacts/$target-" > "$work/$target.log" 2>&1; then
    grep -E "stat::number_of_executed_units|cov:" "$work/$target.log" | tail -2 | sed "s/^/  /"
  else
    echo "fuzz_$target: FAILED; the input is in $artifacts, the log in $work/$target.log" >&2
    failed+=("$target")
    status=1
  fi
done

# What libFuzzer and the sanitizers said, at the end where a CI log's tail shows it. The
# exodusII library prints its own messages on every file it cannot open (tab-indented lines,
# and a "Warning/Error" heading); they are normal for a fuzzer's inputs and are left out.
for target in "${failed[@]}"; do
  log="$work/$target.log"
  echo "fuzz_$target: why it failed ($log, without the readers' own messages):" >&2
  grep -vE $'^\t|^Exodus Library Warning/Error' "$log" |
    grep -E "==[0-9]+==|SUMMARY|Sanitizer|^\*\*\* |deadly signal|Test unit written|out-of-memory|timeout|runtime error|leak|libFuzzer|^MS:" |
    head -25 | sed "s/^/  /" >&2 || true
  echo "  last lines:" >&2
  grep -vE $'^\t|^Exodus Library Warning/Error|^$' "$log" | tail -8 | sed "s/^/  /" >&2 || true
done
exit $status
