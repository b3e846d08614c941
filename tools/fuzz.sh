#!/usr/bin/env bash
# Runs every cargo-fuzz (libFuzzer) target of fuzz/ for SECONDS each (default 60) and prints
# per target the executions, the speed and whether it found anything:
#
#   bash tools/fuzz.sh [SECONDS] [TARGET...]
#
# Needs the nightly toolchain (rustup toolchain install nightly) and cargo-fuzz (installed
# from crates.io when missing). The seed corpus under fuzz/corpus/<target> is kept in the
# repository and only read; what the fuzzer adds goes to target/fuzz-corpus/<target>. A
# crash, panic, leak or timeout is saved under fuzz/artifacts/<target>/ and fails the script;
# reproduce it with `cargo +nightly fuzz run -O <target> <file>` in fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
secs="${1:-60}"
shift || true
if ! cargo +nightly --version >/dev/null 2>&1; then
  echo "fuzz.sh: the nightly toolchain is needed (rustup toolchain install nightly)" >&2
  exit 2
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
  cargo install cargo-fuzz
fi
cd fuzz
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(cargo +nightly fuzz list)
fi
if ! cargo +nightly fuzz build -O >"$root/target/fuzz-build.log" 2>&1; then
  tail -40 "$root/target/fuzz-build.log" >&2
  exit 2
fi
triple=$(rustc +nightly -vV | sed -n 's/^host: //p')
fail=0
for t in "${targets[@]}"; do
  scratch="$root/target/fuzz-corpus/$t"
  mkdir -p "$scratch" "corpus/$t"
  log="$root/target/fuzz-$t.log"
  # The binaries built above, run directly: a source edit during the run rebuilds nothing.
  mkdir -p "artifacts/$t"
  if "target/$triple/release/$t" "$scratch" "corpus/$t" -artifact_prefix="artifacts/$t/" \
      -max_total_time="$secs" -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
      >"$log" 2>&1; then
    status=ok
  else
    status=FOUND
    fail=1
  fi
  runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' | tail -1 || true)
  speed=$(grep -Eo 'stat::average_exec_per_sec: *[0-9]+' "$log" | grep -Eo '[0-9]+$' | tail -1 || true)
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 || true)
  echo "$status $t: ${runs:-?} executions in ${secs} s (${speed:-?}/s), ${cov:-cov: ?}"
  if [ "$status" = FOUND ]; then
    grep -E 'ERROR|panicked|SUMMARY|Test unit written|artifact' "$log" | head -20 || true
  fi
done
exit $fail
