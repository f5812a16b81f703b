#!/usr/bin/env bash
# cases/common/trade.sh with a trade.conf that runs settings side by side (intermittent_bursts':
# parallel = 2), on a stand-in for the case's program (a script that takes 1 s a setting, 5 s for
# duration_60, and writes a results.tsv): two settings at a time, a slot freed by whichever ends
# first (the short settings go on beside the long one); a setting that fails makes the trade
# exit 1; SIGTERM to the trade reaches every setting running, which checkpoints (exit 3), and the
# trade exits 3; run again, it keeps what was done and runs the rest.
#   tests/cases/trade_parallel_test.sh
set -uo pipefail
source "$(dirname "$0")/preamble.sh"
build=$scratch/build
mkdir -p "$build/bin"
cat >"$build/bin/intermittent_bursts" <<'STUB'
#!/usr/bin/env bash
out=""; while [ $# -gt 0 ]; do [ "$1" = --out ] && out=$2; shift; done
name=$(basename "$out") events=$(dirname "$0")/../events
trap 'echo "term $name" >>"$events"; exit 3' TERM
echo "start $name" >>"$events"
seconds=1; [ "$name" = duration_60 ] && seconds=5
sleep "$seconds" & wait $!
[ "$name" = seed_3 ] && [ -n "${FAIL_SEED_3:-}" ] && exit 6
mkdir -p "$out" && printf 'cost_particle_steps\t1e9\ncost_run_seconds\t1\n' >"$out/results.tsv"
echo "end $name" >>"$events"
STUB
chmod +x "$build/bin/intermittent_bursts"
trade() { bash cases/common/trade.sh intermittent_bursts "$build" "$scratch/trade.tsv" >"$scratch/log" 2>&1; }
at_most_two() {  # the most settings running at once, from the events
  awk '$1 == "start" {n++; if (n > m) m = n} $1 == "end" || $1 == "term" {n--} END {print m}' "$build/events"
}

# all ten settings, two at a time: duration_60's 5 s beside five of the others, then the last two
start=$(date +%s.%N)
trade; rc=$?
took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
[ $rc -eq 0 ] || fail "the trade exited $rc: $(tail -3 "$scratch/log")"
[ "$(at_most_two)" = 2 ] || fail "$(at_most_two) settings at once, not 2"
[ "$(grep -c '^end' "$build/events")" = 10 ] || fail "not every setting ran once"
# one at a time it takes 14 s; two at a time 7 s when a slot goes to whichever setting ends first,
# 9 s when each waits for the oldest (the slot beside duration_60 idles from its second short run)
awk -v t="$took" 'BEGIN {exit !(t < 8)}' || fail "the trade took $took s: a slot waited for the long setting"
[ -s "$scratch/trade.tsv" ] && [ "$(grep -vc '^#' "$scratch/trade.tsv")" = 11 ] || fail "no table of ten settings"

# a setting that fails: exit 1, no table
rm -rf "$build/cases" "$build/events" "$scratch/trade.tsv"
FAIL_SEED_3=1 trade; rc=$?
[ $rc -eq 1 ] || fail "a failed setting gave exit $rc, not 1"
[ ! -e "$scratch/trade.tsv" ] || fail "a table was written although a setting failed"

# SIGTERM in the middle: the settings running get it, the trade exits 3; again, it finishes
rm -rf "$build/cases" "$build/events"
bash cases/common/trade.sh intermittent_bursts "$build" "$scratch/trade.tsv" >"$scratch/log" 2>&1 & pid=$!
sleep 2.5
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 3 ] || fail "an interrupted trade exited $rc, not 3"
[ "$(grep -c '^term' "$build/events")" = 2 ] || fail "$(grep -c '^term' "$build/events") settings got the signal, not the 2 running"
pgrep -f "$build/bin" >/dev/null && fail "a setting still runs after the trade ended"
done_before=$(grep -c '^end' "$build/events")
trade; rc=$?
[ $rc -eq 0 ] || fail "the resumed trade exited $rc"
[ "$(grep -c 'done before, kept' "$scratch/log")" = "$done_before" ] || fail "the resumed trade did not keep the $done_before settings done"
[ $status -eq 0 ] && echo "trade.sh: two settings at a time, failures and SIGTERM reported, resumed: ok"
exit $status
