#!/usr/bin/env bash
# Runs the FAP decoder fuzzer for a bounded time (FUZZ_SECONDS, default 60) on a seed corpus
# built at run time in a temporary directory: every .fap/.fdp under ../shared/data/fap (if
# present) plus a few hand-written edge cases. Nothing is copied into the project.
set -euo pipefail
bin=${1:?usage: run_fuzz.sh FUZZER_BINARY}
seconds=${FUZZ_SECONDS:-60}
here="$(cd "$(dirname "$0")/../.." && pwd)"
shared="${FAPMUSCLE_SHARED:-$here/../shared}/data/fap"
work="$(mktemp -d "${TMPDIR:-/tmp}/fap_fuzz.XXXXXX")"
trap 'rm -rf "$work"' EXIT
corpus="$work/corpus"
mkdir -p "$corpus"

if [ -d "$shared" ]; then
  n=0
  while IFS= read -r -d '' f; do
    n=$((n + 1))
    cp "$f" "$corpus/shared_$n"
  done < <(find "$shared" -type f \( -name '*.fap' -o -name '*.fdp' \) -print0)
  echo "run_fuzz: $n seeds from $shared"
else
  echo "run_fuzz: $shared is absent; hand-written seeds only"
fi

mask() {  # mask FAP... : a 68-token mask line with those FAPs set
  local bits=() i
  for ((i = 0; i < 68; i++)); do bits[i]=0; done
  for i in "$@"; do bits[i - 1]=1; done
  echo "${bits[*]}"
}
printf '2.1 seed 25 2\n%s\n0 120 -30\n%s\n1 240\n' "$(mask 3 19)" "$(mask 3)" >"$corpus/basic"
printf '# c\r\n2.0 two words 30.5 1\r\n%s 0\r\n0 3 7 20 0 1 50 6 10 0 1 1.5' "$(mask 1 2 3)" \
  >"$corpus/xface_subfields_crlf"
printf '2.1 g 25 1\n%s\n0 5 2 99\n' "$(mask 1 2 3)" >"$corpus/greta_short"
printf '2.1 p 25 1\n%s\n0 50 -7\n' "$(mask 4 6)" >"$corpus/pairs"
printf '<xfdp><head><fapu ENS0="51" ES0="69" IRISD0="16" MNS0="30" MW0="50"/></head><fdp affects="m" index="1" name="2.1"><indices>1 2</indices><influence fap="2" type="t" weight="0.3"/></fdp></xfdp>' \
  >"$corpus/fdp"

mkdir -p "$work/crashes"
"$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
  -artifact_prefix="$work/crashes/" -print_final_stats=1 "$corpus" 2>"$work/log" || {
  status=$?
  tail -50 "$work/log"
  for c in "$work"/crashes/*; do
    [ -e "$c" ] && { echo "run_fuzz: failing input (base64):"; base64 "$c" | head -20; }
  done
  echo "run_fuzz: FAILED (status $status)"
  exit 1
}
grep -E '^stat::(number_of_executed_units|peak_rss_mb)|^Done' "$work/log" || true
echo "run_fuzz: passed ($seconds s)"
