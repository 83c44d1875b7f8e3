#!/usr/bin/env bash
# Fault trials of `mtp simulate --out` (issue 20), too slow for the unit tests (about 30 s):
#  1. kill -9 around the creation of the run file (spread over 0-1.5x the time the file takes to
#     appear), N trials: the path holds a readable run (interrupted or success) or nothing, never an
#     unreadable file.
#  2. kill -9 in the middle of a real-time run, 5 trials: readable, interrupted; prints how much of
#     the run before the kill is missing from the file (kill time − start − last tick, less the same
#     figure of a run stopped by SIGTERM, which loses nothing: the start-up's share).
#  3. SIGTERM in the middle of a run: exit 128+15, the summary printed, run-info says stopped.
#  4. Disk full: a 1 MiB tmpfs in a private mount namespace (root; the mount vanishes with the
#     namespace), else a file-size limit: exit 1 naming the file; run-info says failed with the
#     reason; a CSV leaves no file.
# Usage: tests/faults/run-fault-trials.sh PATH/TO/mtp [TRIALS]   (ctest: label "slow")
set -uo pipefail
MTP=${1:?usage: $0 PATH/TO/mtp [TRIALS]}
TRIALS=${2:-31}
work=$(mktemp -d "${TMPDIR:-/tmp}/mtp-fault-trials.XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
status_of() { sed -n 's/.*"status":"\([a-z]*\)".*/\1/p' <<<"$1"; }
field_of() { sed -n "s/.*\"$2\":\([^,}]*\).*/\1/p" <<<"$1"; }
now_ms() { date +%s%3N; }

hold="$work/hold.csv"
printf 't_s,x_um,y_um\n0,0,0\n600,0,0\n' >"$hold"
short="$work/short.csv"
printf 't_s,x_um,y_um\n0,0,0\n20,0,0\n' >"$short"

# 1. kill -9 during creation. First: how long the file takes to appear here.
run="$work/create.mtprun"
t_create=100000
for ((i = 0; i < 3; i++)); do  # the quickest of three (the first start may read the libraries from disk)
  rm -f "$run"
  t0=$(now_ms)
  "$MTP" simulate --path line --out "$run" >/dev/null 2>&1 &
  pid=$!
  while [[ ! -e $run ]] && kill -0 "$pid" 2>/dev/null; do sleep 0.001; done
  t=$(($(now_ms) - t0))
  ((t < t_create)) && t_create=$t
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
done
present=0 absent=0 temps=0
for ((i = 0; i < TRIALS; i++)); do
  rm -f "$run" "$run-wal" "$run-shm"
  "$MTP" simulate --path line --out "$run" >/dev/null 2>&1 &
  pid=$!
  sleep "$(awk -v t="$t_create" -v i="$i" -v n="$TRIALS" 'BEGIN { printf "%.3f", t * 1.5 * i / n / 1000 }')"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  n=$(find "$work" -maxdepth 1 -name '.create.mtprun.tmp-*' | wc -l)
  temps=$((temps + n))
  find "$work" -maxdepth 1 -name '.create.mtprun.tmp-*' -delete
  if [[ -e $run ]]; then
    present=$((present + 1))
    info=$("$MTP" run-info "$run" 2>&1) || fail "creation trial $i: unreadable run file: $info"
    st=$(status_of "$info")
    [[ $st == interrupted || $st == success ]] || fail "creation trial $i: status '$st'"
  else
    absent=$((absent + 1))
  fi
done
echo "kill -9 during creation (file appears after $t_create ms; kills spread over 0-$((t_create * 3 / 2)) ms):" \
  "$TRIALS trials, $present run files (all readable), $absent not yet created, $temps temporaries left beside"

# 2. SIGTERM (also gives the start-up share of the kill trials' figure).
run="$work/term.mtprun"
"$MTP" simulate --realtime --path "$short" --out "$run" >"$work/term.out" 2>/dev/null &
pid=$!
sleep 2
sent=$(now_ms)
kill -TERM "$pid"
wait "$pid"
rc=$?
took=$(($(now_ms) - sent))
[[ $rc == 143 ]] || fail "SIGTERM: exit $rc"
grep -q '"stopped_by":"SIGTERM"' "$work/term.out" || fail "SIGTERM: no summary: $(cat "$work/term.out")"
info=$("$MTP" run-info "$run")
[[ $(status_of "$info") == stopped ]] || fail "SIGTERM: run-info $info"
samples=$(field_of "$info" samples)
((samples > 0)) || fail "SIGTERM: no samples"
start_ms=$(date -d "$(sed -n 's/.*"start":"\([^"]*\)".*/\1/p' <<<"$info")" +%s%3N)
baseline=$((sent - start_ms - samples))  # ms from opening the file to the first tick, + signal latency
echo "SIGTERM: exit $rc after $took ms, summary printed, run-info: stopped, $samples samples" \
  "(start-up before the first tick: $baseline ms)"


# 3. kill -9 mid-run: what the file lacks.
losses=()
for ((i = 0; i < 5; i++)); do
  run="$work/kill.mtprun"
  rm -f "$run" "$run-wal" "$run-shm"
  "$MTP" simulate --realtime --path "$short" --out "$run" >/dev/null 2>&1 &
  pid=$!
  sleep "2.$((i * 2))"
  kill -9 "$pid"
  killed=$(now_ms)
  wait "$pid" 2>/dev/null
  info=$("$MTP" run-info "$run" 2>&1) || {
    fail "kill trial $i: unreadable: $info"
    continue
  }
  [[ $(status_of "$info") == interrupted ]] || fail "kill trial $i: status $(status_of "$info")"
  start=$(sed -n 's/.*"start":"\([^"]*\)".*/\1/p' <<<"$info")
  "$MTP" report "$run" --format csv --table ticks --out "$work/kill.csv" >/dev/null 2>&1 || fail "kill trial $i: no CSV"
  last=$(tail -n 1 "$work/kill.csv" | cut -d, -f1)
  rm -f "$work/kill.csv"
  start_ms=$(date -d "$start" +%s%3N)
  losses+=("$(awk -v k="$killed" -v s="$start_ms" -v l="$last" -v b="$baseline" 'BEGIN { printf "%d", k - s - l * 1000 - b }')")
done
echo "kill -9 mid-run: 5 trials, all interrupted; run time before the kill missing from the file: ${losses[*]} ms"

# 4. Disk full.
full="$work/full"
mkdir -p "$full"
disk_full() {
  # $1 = output name; prints the command's stderr, then "rc=N", then run-info (if any). The run file
  # on a real-time run (it fills the disk in a few seconds), the CSV on the virtual clock.
  if [[ $1 == *.mtprun ]]; then
    "$MTP" simulate --realtime --path "$short" --out "$full/$1" 2>&1 >/dev/null
  else
    "$MTP" simulate --path "$hold" --out "$full/$1" 2>&1 >/dev/null
  fi
  echo "rc=$?"
  [[ $1 == *.mtprun ]] && "$MTP" run-info "$full/$1" 2>&1
  ls -A "$full"
}
if [[ $(id -u) == 0 ]] && unshare -m true 2>/dev/null; then
  how="1 MiB tmpfs"
  export -f disk_full
  export MTP hold short full
  run_out=$(unshare -m bash -c 'mount -t tmpfs -o size=1m tmpfs "$full" && disk_full full.mtprun')
  csv_out=$(unshare -m bash -c 'mount -t tmpfs -o size=1m tmpfs "$full" && disk_full full.csv')
else
  how="file-size limit (ulimit -f 1024)"
  run_out=$( (ulimit -f 1024; disk_full full.mtprun))
  csv_out=$( (ulimit -f 1024; disk_full full.csv))
fi
grep -q 'rc=1' <<<"$run_out" || fail "disk full ($how): run file: $run_out"
grep -q 'full.mtprun' <<<"$run_out" || fail "disk full: the message does not name the file: $run_out"
info=$(grep '"status"' <<<"$run_out")
if [[ $how == *tmpfs* ]]; then
  [[ $(status_of "$info") == failed ]] || fail "disk full: run-info: $run_out"
  grep -q 'full' <<<"$(sed -n 's/.*"reason":"\([^"]*\)".*/\1/p' <<<"$info")" || fail "disk full: reason: $info"
fi
grep -q 'rc=1' <<<"$csv_out" || fail "disk full ($how): CSV: $csv_out"
grep -q 'full.csv$' <<<"$csv_out" && fail "disk full: a truncated CSV was left: $csv_out"
echo "disk full ($how): run file exit 1, run-info $(status_of "$info") ($(sed -n 's/.*"reason":"\([^"]*\)".*/\1/p' <<<"$info")," \
  "$(field_of "$info" samples) samples); CSV exit 1, no file left"

if ((failures > 0)); then
  echo "$failures fault trial(s) failed"
  exit 1
fi
echo "all fault trials passed"
