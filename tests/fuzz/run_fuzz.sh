#!/usr/bin/env bash
# Runs every libFuzzer target on its seed corpus (tests/fuzz/corpus/<target>)
# for SECONDS each; new inputs go to a scratch corpus, so the repository's
# seeds stay as committed. A crash, leak, sanitizer report or broken
# invariant fails the run and leaves the reproducer in the scratch folder.
#   smoke (tools/spacs test --full):  run_fuzz.sh build/fuzz 30
#   longer (README "Fuzzing"):        run_fuzz.sh build/fuzz 3600
set -euo pipefail
build=$(cd "$1" && pwd) seconds=${2:-30}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
scratch=$(mktemp -d /tmp/spacs-fuzz-XXXXXX)
status=0
for target in fuzz_host_batch fuzz_tcp_frame fuzz_offset_log fuzz_scenario fuzz_aircraft; do
  mkdir -p "$scratch/$target"
  echo "fuzz: $target for ${seconds} s"
  if ! (cd "$scratch" && "$build/bin/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
          -print_final_stats=1 "$scratch/$target" "$root/tests/fuzz/corpus/$target" > "$scratch/$target.log" 2>&1); then
    echo "fuzz: $target FAILED; reproducer and log in $scratch"; tail -30 "$scratch/$target.log"; status=1
  else
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$scratch/$target.log" | tr '\n' ' '; echo
  fi
done
[ $status -eq 0 ] && rm -rf "$scratch"
exit $status
