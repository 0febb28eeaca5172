#!/usr/bin/env bash
# Runs one libFuzzer target of the fuzz preset from its seeds:
#
#     tests/fuzz/run_fuzzer.sh FUZZER SEED_LIST [libFuzzer flags…]
#
# SEED_LIST (written by tests/fuzz/CMakeLists.txt, build/fuzz/tests/fuzz/<name>.seeds) names seed
# files and directories, one per line, the found inputs of regressions/<name>/ among them. They are
# replayed once each, then copied into a scratch corpus (libFuzzer writes into its corpus, and the
# checkout must stay as it is) and fuzzed with the flags given, e.g. -max_total_time=10 or
# -runs=1000000. An input that crashes, leaks, hangs (-timeout, 10 s) or exhausts memory is saved
# as SEED_LIST's directory/<name>-findings/<kind>-<sha1>: copy it into regressions/<name>/.
set -euo pipefail
fuzzer=$1
seed_list=$2
shift 2
name=$(basename "$seed_list" .seeds)
findings="$(cd "$(dirname "$seed_list")" && pwd)/${name}-findings"
corpus=$(mktemp -d "${TMPDIR:-/tmp}/rtcal-corpus-${name}-XXXXXX")
trap 'rm -rf "$corpus"' EXIT
mkdir -p "$findings"

inputs=()
while IFS= read -r line; do
  [[ -z "$line" ]] && continue
  if [[ -d "$line" ]]; then
    while IFS= read -r -d '' file; do inputs+=("$file"); done < <(find "$line" -type f -print0)
  else
    inputs+=("$line")
  fi
done <"$seed_list"
((${#inputs[@]} > 0)) || { echo "run_fuzzer: $seed_list names no input" >&2; exit 1; }

common=(-timeout=10 -rss_limit_mb=2048 -artifact_prefix="$findings/" -print_final_stats=1)
echo "== $name: replaying ${#inputs[@]} seeds and found inputs"
"$fuzzer" "${common[@]}" "${inputs[@]}"

i=0
for file in "${inputs[@]}"; do
  cp "$file" "$corpus/$((i++))-$(basename "$file")"
done
echo "== $name: fuzzing $* from ${#inputs[@]} seeds"
"$fuzzer" "${common[@]}" "$@" "$corpus"
