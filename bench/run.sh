#!/usr/bin/env bash
# Runs the benchmarks (single thread) and prints the figures the README reports.
set -euo pipefail
build=${1:-build}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(free -g | awk '/Mem:/{print $2}') GB"
"$build/bench/bench_kernel" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
"$build/bench/bench_io" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
"$build/bench/bench_ops" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
"$build/bench/bench_match" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
