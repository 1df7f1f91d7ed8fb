#!/usr/bin/env bash
# Issue #4's performance goal, as a user times it: `hexmatch match` of the benchmark assembly
# (bench_match.cpp: a 1M-hex block against a 250k-hex block, 100x100 against 70x70, --modify b)
# against reading and writing the same files with the same tool (`hexmatch convert` of each
# block: the same reads, with the same checks, and writes of as many hexes). Runs are
# interleaved, ROUNDS of each (default 12), and the medians printed: end to end (each process
# from start to exit, as `time` shows it), and the steps inside `hexmatch match` as its
# --report gives them.
#   bench/cli.sh [BUILD_DIR] [ROUNDS]
set -euo pipefail
build=${1:-build}
rounds=${2:-12}
hexmatch="$build/libhexdual/tools/hexmatch/hexmatch"
tmp=${TMPDIR:-/tmp}
a="$tmp/hexmatch-bench-a-100x100-70x51.vtu"
b="$tmp/hexmatch-bench-b-100x100-70x51.vtu"
if [ ! -f "$a" ] || [ ! -f "$b" ]; then # (the benchmark writes them on its first run)
  "$build/bench/bench_match" --benchmark_filter=ReadWrite >/dev/null
fi
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
python3 - "$hexmatch" "$a" "$b" "$tmp" "$rounds" <<'PY'
import json, os, statistics as st, subprocess, sys, time
hexmatch, a, b, tmp, rounds = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5])
out, rep = os.path.join(tmp, "hexmatch-cli-out.vtu"), os.path.join(tmp, "hexmatch-cli-report.json")
copy_a, copy_b = os.path.join(tmp, "hexmatch-cli-a.vtu"), os.path.join(tmp, "hexmatch-cli-b.vtu")
def timed(args):
    t = time.perf_counter()
    subprocess.run([hexmatch] + args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t
match, convert, steps = [], [], []
for _ in range(rounds):
    match.append(timed(["match", a, b, "-o", out, "--modify", "b", "--surface-a", "6",
                        "--surface-b", "5", "--report", rep, "-q"]))
    convert.append(timed(["convert", a, copy_a]) + timed(["convert", b, copy_b]))
    s = json.load(open(rep))["seconds_by_step"]
    steps.append(s)
for f in (out, rep, copy_a, copy_b):
    os.remove(f)
med = lambda xs: st.median(xs)
m, c = med(match), med(convert)
print("end to end (median of %d):  hexmatch match %.3f s,  hexmatch convert A + B %.3f s:  %.2fx"
      % (rounds, m, c, m / c))
r, w, x = (med([s[k] for s in steps]) for k in ("read", "write", "match"))
# (Not a ratio to reading and writing: this write takes the blocks of the side that may not
# change, compressed on another thread while the match ran.)
print("inside hexmatch match:      read %.3f s, match %.3f s, write %.3f s (medians)" % (r, x, w))
ends = [x / y for x, y in zip(match, convert)]
print("end to end over the runs:   %.2f-%.2fx" % (min(ends), max(ends)))
PY
