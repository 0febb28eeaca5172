#!/usr/bin/env bash
# Whole-process time of `rtcal_ba bal` against Ceres' own bundle_adjuster example on the same BAL
# problems, with the example's settings (not a test: run by hand, no assertions).
#
#   tests/bench/bal_vs_bundle_adjuster.sh BUNDLE_ADJUSTER RTCAL_BA [REPEATS] PROBLEM.txt...
#
# BUNDLE_ADJUSTER is the example built outside the project from Ceres' source (Debian:
# `apt-get source ceres-solver`, then examples/bundle_adjuster.cc and bal_problem.cc compiled
# against the installed libceres, gflags and glog); no Ceres example code is in rtcal. PROBLEM
# files are plain BAL text; give both solvers the same observations: where `rtcal_ba bal` leaves
# some out (behind their camera), pass the problem `rtcal_adjust_bench --write-kept DIR` wrote.
#
# Both run at the example's settings: DENSE_SCHUR (rtcal's dense Schur), Levenberg–Marquardt,
# function and gradient tolerance 1e-16, parameter tolerance 1e-8, at most 50 iterations, the
# last point kept at the limit; each at 1 and 2 threads, REPEATS times (default 3), alternating.
# Printed per problem and thread count: the median wall time of the whole process (/usr/bin/time),
# the solver's own time, iterations and final cost of each, and rtcal / example.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,17p' "$0" >&2
  exit 2
fi
example=$1
rtcal=$2
shift 2
repeats=3
if [[ $1 =~ ^[0-9]+$ ]]; then
  repeats=$1
  shift
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The median of the numbers on standard input.
median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

for problem in "$@"; do
  name=$(basename "$problem")
  for threads in 1 2; do
    : >"$work/example.wall"
    : >"$work/rtcal.wall"
    for ((r = 0; r < repeats; ++r)); do
      /usr/bin/time -f "%e" -o "$work/time" "$example" --input="$problem" \
        --linear_solver=dense_schur --num_iterations=50 --num_threads="$threads" \
        >"$work/example.log" 2>&1
      cat "$work/time" >>"$work/example.wall"
      /usr/bin/time -f "%e" -o "$work/time" "$rtcal" bal "$problem" --quiet \
        --threads "$threads" --max-iterations 50 --function-tolerance 1e-16 \
        --gradient-tolerance 1e-16 --parameter-tolerance 1e-8 --keep-at-limit \
        --output "$work/adjusted.txt" >"$work/rtcal.log"
      cat "$work/time" >>"$work/rtcal.wall"
    done
    example_wall=$(median <"$work/example.wall")
    rtcal_wall=$(median <"$work/rtcal.wall")
    # The example counts its start as a step; rtcal counts iterations after it.
    example_steps=$(awk '/^Successful steps/ {s += $NF} /^Unsuccessful steps/ {s += $NF} END {print s - 1}' "$work/example.log")
    example_solve=$(awk '/^Total/ {print $2}' "$work/example.log")
    example_cost=$(awk '/^Final/ {print $2}' "$work/example.log")
    rtcal_steps=$(awk '/^  iterations/ {print $2}' "$work/rtcal.log")
    rtcal_solve=$(awk '/^  solve time/ {print $3}' "$work/rtcal.log")
    rtcal_cost=$(awk '/^  final cost/ {print $3; exit}' "$work/rtcal.log")
    printf '%s, %d thread(s): example %.2f s (solve %.2f s, %d iterations, cost %.7e); rtcal %.2f s (solve %.2f s, %d iterations, cost %.7e); rtcal / example %.2f\n' \
      "$name" "$threads" "$example_wall" "$example_solve" "$example_steps" "$example_cost" \
      "$rtcal_wall" "$rtcal_solve" "$rtcal_steps" "$rtcal_cost" \
      "$(awk -v a="$rtcal_wall" -v b="$example_wall" 'BEGIN {print a / b}')"
  done
done
