#!/usr/bin/env bash
# The by-hand fuzz campaign: every target (or those named) of a fuzz tree to a number of
# executions, one after another, with a Markdown table of the outcome.
#
#     tests/fuzz/campaign.sh [-C BUILD_DIR] [-n RUNS] [-t SECONDS] [-m BYTES] [TARGET…]
#
# BUILD_DIR: the fuzz preset's tree (default build/fuzz). RUNS: executions per target (default
# 1000000). SECONDS: a cap per target (default none). BYTES: the longest input (libFuzzer's
# -max_len; default the longest seed): the bundled range tables and exposure logs are 20–80 kB, and
# inputs that long run at a tenth of the rate of 4 kB ones, which reach every row a reader parses. Each target runs through run_fuzzer.sh from
# its seeds; its log is BUILD_DIR/tests/fuzz/<name>.campaign.log and the table is printed and
# appended to BUILD_DIR/tests/fuzz/campaign.md. A target whose run ends early (a crash, a leak, a
# hang, an escaped exception) is marked "finding": its input is in <name>-findings/.
# Two campaigns may run side by side (one per core): each fuzzer has its own corpus and calib copy.
#
# ASan keeps one frame of each allocation's stack (malloc_context_size=1): a quarter faster on the
# YAML readers, whose allocations dominate; a finding is replayed with full stacks by running its
# target on the saved input.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=build/fuzz
runs=1000000
cap=0
max_len=0
while getopts "C:n:t:m:" option; do
  case $option in
    C) build=$OPTARG ;;
    n) runs=$OPTARG ;;
    t) cap=$OPTARG ;;
    m) max_len=$OPTARG ;;
    *) echo "usage: $0 [-C BUILD_DIR] [-n RUNS] [-t SECONDS] [-m BYTES] [TARGET…]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
dir="$build/tests/fuzz"
[[ -d "$dir" ]] || { echo "campaign: $dir does not exist: build the fuzz preset first" >&2; exit 2; }
targets=("$@")
if ((${#targets[@]} == 0)); then
  for seeds in "$dir"/*.seeds; do targets+=("$(basename "$seeds" .seeds)"); done
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:malloc_context_size=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
limit=()
((cap > 0)) && limit+=(-max_total_time="$cap")
((max_len > 0)) && limit+=(-max_len="$max_len")

table="| target | executions | exec/s | wall s | peak RSS MB | result |
|---|---|---|---|---|---|"
for name in "${targets[@]}"; do
  log="$dir/$name.campaign.log"
  start=$(date +%s)
  if bash "$here/run_fuzzer.sh" "$dir/fuzz_$name" "$dir/$name.seeds" -runs="$runs" "${limit[@]}" \
      >"$log" 2>&1; then
    status=ok
  else
    status=finding
  fi
  wall=$(($(date +%s) - start))
  figure() { grep -E "^stat::$1:" "$log" | tail -1 | awk '{print $2}'; }
  executions=$(figure number_of_executed_units)
  result="0 crashes, 0 leaks, 0 hangs"
  [[ $status == finding ]] && result="finding: see $name-findings/ and $log"
  [[ $status == ok && ${executions:-0} -lt $runs ]] && result="stopped at the cap, no finding"
  row="| $name | ${executions:-?} | $(figure average_exec_per_sec) | $wall | $(figure peak_rss_mb) | $result |"
  echo "$row"
  table+=$'\n'"$row"
done
{
  echo
  echo "Fuzz campaign $(date -u +%Y-%m-%dT%H:%MZ), $(git -C "$here" rev-parse --short HEAD), $runs runs per target${limit[*]:+, ${limit[*]}}"
  echo
  echo "$table"
} >>"$dir/campaign.md"
echo "$table"
