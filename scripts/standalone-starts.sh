#!/usr/bin/env bash
# Starts the standalone app (debug, assert_process_allocs, dummy backend) under Xvfb N
# times in a row, each until its editor's window appears, then quits it; with
# FULCRUM_LOAD=1 (the default) both cores are kept busy meanwhile (one `yes` per core).
# Counts the starts whose window appeared at the app's first try, those for which the app
# had to start itself again (it says so on stderr), and those with no window within
# FULCRUM_START_WAIT_S (30 s). Fails if any start had no window, or if the app restarted.
#   scripts/standalone-starts.sh [N]       (N = 200)
# (A build that does not say "starting again" when it restarts counts as first-try.)
# Needs: xvfb, xdotool (scripts/setup). Output: "${CARGO_TARGET_DIR:-target}/standalone-starts/"
# (the log of each start that did not show its window at the first try).
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-200}"
wait_s="${FULCRUM_START_WAIT_S:-30}"
target="${CARGO_TARGET_DIR:-$PWD/target}"
export CARGO_TARGET_DIR="$target"
out="$target/standalone-starts"
rm -rf "$out"
mkdir -p "$out"

# FULCRUM_STANDALONE_APP: another build of the app to start instead (to compare).
app="${FULCRUM_STANDALONE_APP:-}"
if [ -z "$app" ]; then
  cargo build -p fulcrum-standalone --features assert_process_allocs
  app="$target/debug/fulcrum-standalone"
fi

pids=()
pid=
cleanup() {
  for p in "${pids[@]}" $pid; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

display=":${FULCRUM_XVFB_DISPLAY:-96}"
Xvfb "$display" -screen 0 1280x860x24 -nolisten tcp >"$out/xvfb.log" 2>&1 &
pids+=($!)
export DISPLAY="$display"
for _ in $(seq 100); do xdpyinfo >/dev/null 2>&1 && break; sleep 0.1; done
if [ "${FULCRUM_LOAD:-1}" = 1 ]; then
  for _ in $(seq "$(nproc)"); do
    yes >/dev/null &
    pids+=($!)
  done
fi

first=0
restarted=0
missing=0
for i in $(seq 1 "$n"); do
  log="$out/start-$i.log"
  t0=$(date +%s%N)
  "$app" -b dummy >"$log" 2>&1 &
  pid=$!
  shown=0
  for _ in $(seq 1 $((wait_s * 10))); do
    if xdotool search --name Fulcrum >/dev/null 2>&1; then
      shown=1
      break
    fi
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  ms=$((($(date +%s%N) - t0) / 1000000))
  kill "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  pid=
  if [ "$shown" = 0 ]; then
    missing=$((missing + 1))
    echo "start $i: no window after $ms ms (log: $log)"
  elif grep -q "starting again" "$log"; then
    restarted=$((restarted + 1))
    echo "start $i: window after $ms ms, after the app restarted (log: $log)"
  else
    first=$((first + 1))
    echo "start $i: window after $ms ms"
    rm -f "$log"
  fi
  # The next start must not find this one's window.
  for _ in $(seq 50); do
    xdotool search --name Fulcrum >/dev/null 2>&1 || break
    sleep 0.1
  done
done
echo "$n starts: $first with the window at the first try, $restarted after the app" \
  "restarted, $missing without a window"
[ "$first" = "$n" ]
