#!/usr/bin/env bash
# valgrind memcheck of a full `cosim run` of every example (FMI 2.0 and 3.0 archives under
# target/ssp), with a short stop time. Fails on any memcheck error and on any byte
# definitely or indirectly lost; prints each run's summary.
#
#   bash tools/valgrind.sh [STOP_TIME]      (default 0.02 s; needs tools/setup.sh first)
set -euo pipefail
cd "$(dirname "$0")/.."
stop="${1:-0.02}"
if ! command -v valgrind >/dev/null; then
  echo "valgrind.sh: valgrind is not installed (Debian: apt-get install valgrind)" >&2
  exit 2
fi
cosim=target/release/cosim
shopt -s nullglob
ssps=(target/ssp/fmi2/*.ssp target/ssp/fmi3/*.ssp)
if [ ! -x "$cosim" ] || [ ${#ssps[@]} -eq 0 ]; then
  echo "valgrind.sh: $cosim or target/ssp/*/*.ssp missing: run bash tools/setup.sh" >&2
  exit 2
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Every example as it is, and the paper's scenario once more with error control, which takes,
# restores and frees FMU states on every step.
runs=()
for ssp in "${ssps[@]}"; do runs+=("$ssp|"); done
for ssp in "${ssps[@]}"; do
  case "$ssp" in */paper_ladrc.ssp) runs+=("$ssp|--error-control 1e-6") ;; esac
done
fail=0
i=0
for run in "${runs[@]}"; do
  ssp="${run%%|*}"
  extra="${run#*|}"
  i=$((i + 1))
  name="$(basename "$(dirname "$ssp")")/$(basename "$ssp" .ssp)${extra:+ $extra}"
  log="$out/run$i.log"
  # --errors-for-leak-kinds makes definite/indirect leaks count as errors for the exit code.
  if valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
      --errors-for-leak-kinds=definite,indirect --error-exitcode=99 --log-file="$log" \
      "$cosim" run "$ssp" --stop-time "$stop" --step 1e-3 --log quiet $extra \
      --output "$out/result.csv" >/dev/null 2>"$out/stderr"; then
    status=ok
  else
    status=FAIL
    fail=1
  fi
  errors=$(grep -Eo 'ERROR SUMMARY: [0-9,]+ errors' "$log" | tail -1)
  definite=$(grep -Eo 'definitely lost: [0-9,]+ bytes in [0-9,]+ blocks' "$log" | tail -1)
  indirect=$(grep -Eo 'indirectly lost: [0-9,]+ bytes in [0-9,]+ blocks' "$log" | tail -1)
  echo "$status $name: $errors; ${definite:-definitely lost: 0 bytes}; ${indirect:-indirectly lost: 0 bytes}"
  if [ "$status" = FAIL ]; then
    cat "$out/stderr"
    sed -n '/HEAP SUMMARY/,$p;/Invalid\|uninitialised\|Mismatched/,+12p' "$log" | head -80
  fi
done
exit $fail
