#!/usr/bin/env bash
# Tests the standalone app for real, headless:
#   1. JACK: `jackd --no-realtime --sync -d dummy`, the standalone on it, a MIDI note looped by
#      `jack_midiseq`, the output recorded by `jack_rec` and checked for pitch and release
#      (tests/standalone/check_recording.py); then an MPE phrase looped by a JACK client of
#      ours (tests/standalone/mpe_client.py, JACK-Client from PyPI), each note checked for
#      its own pitch (tests/standalone/check_mpe_recording.py);
#   2. the editor under Xvfb, the on-screen keyboard played with computer keys (xdotool):
#      a screenshot is taken, checked not to be blank, and saved;
# both with the debug build and `assert_process_allocs`: an allocation in the audio
# callback, with the editor open and a note sounding, aborts the app and fails the test.
# Needs (Debian): jackd2, xvfb, xdotool, imagemagick, libasound2-dev, libjack-jackd2-dev,
# and python3 with numpy and JACK-Client (FULCRUM_VENV, as for the plugin tests).
# Output: "${CARGO_TARGET_DIR:-target}/standalone-tests/" (recording, screenshot, logs).
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-$PWD/target}"
export CARGO_TARGET_DIR="$target"
out="$target/standalone-tests"
rm -rf "$out"
mkdir -p "$out"
venv="${FULCRUM_VENV:-$target/plugin-venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check numpy JACK-Client

echo "== build the standalone (debug, assert_process_allocs)"
cargo build -p fulcrum-standalone --features assert_process_allocs
app="$target/debug/fulcrum-standalone"

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

# Waits up to $2 s for the command $1 to succeed.
wait_for() {
  for _ in $(seq 1 $((${2} * 10))); do
    if eval "$1" >/dev/null 2>&1; then return 0; fi
    sleep 0.1
  done
  echo "timed out waiting for: $1" >&2
  return 1
}

# Fails if process $1 (named $2) has exited.
alive() {
  if ! kill -0 "$1" 2>/dev/null; then
    echo "FAIL: $2 has exited (see $out/*.log)" >&2
    tail -20 "$out/$2.log" >&2 || true
    exit 1
  fi
}

display=":${FULCRUM_XVFB_DISPLAY:-97}"
echo "== Xvfb on $display"
Xvfb "$display" -screen 0 1280x860x24 -nolisten tcp >"$out/xvfb.log" 2>&1 &
pids+=($!)
export DISPLAY="$display"
wait_for "xdpyinfo -display $display || xdotool getmouselocation" 10

echo "== JACK: a looped note in, a recording out"
export JACK_NO_AUDIO_RESERVATION=1
export JACK_DEFAULT_SERVER="fulcrum-test-$$"
# A JACK server that was killed before it could unregister stays in JACK's shared-memory
# registry, and once the registry is full jackd refuses to start ("Too many servers
# already active"): a machine that ran these tests many times ends there. With no JACK
# server running, nothing in the registry is live, so it is cleared.
jack_running() {
  local comm
  for comm in /proc/[0-9]*/comm; do
    case "$(cat "$comm" 2>/dev/null)" in jackd | jackdmp) return 0 ;; esac
  done
  return 1
}
if ! jack_running; then
  rm -rf /dev/shm/jack-shm-registry /dev/shm/jack_* /dev/shm/jack-*
fi
# Runs the app on JACK with MIDI from port $1, records its first output for $3 s into $4,
# checks that it is still running (named $2 in the logs), and stops it.
record_app() {
  "$app" -b jack --connect-jack-midi-input "$1" >"$out/$2.log" 2>&1 &
  app_pid=$!
  pids+=($app_pid)
  wait_for "jack_lsp | grep -qi '^fulcrum:'" 120
  jack_lsp >"$out/ports-$2.txt"
  local port
  port="$(grep -m1 -i '^fulcrum:.*_1$' "$out/ports-$2.txt")"
  echo "recording $port"
  jack_rec -f "$4" -d "$3" -b 16 "$port" >"$out/jack_rec-$2.log" 2>&1
  alive "$app_pid" "$2"
  kill "$app_pid"
  wait "$app_pid" 2>/dev/null || true
}
# Synchronous: the dummy driver waits for every client's cycle, so a late cycle on a
# loaded machine delays the graph instead of dropping audio from the recording (in the
# default asynchronous mode the recording lost dozens of periods to xruns).
jackd --no-realtime --sync -d dummy -r 48000 -p 256 >"$out/jackd.log" 2>&1 &
pids+=($!)
wait_for "jack_lsp" 10
# Key 57 (A3, 220 Hz) held for 2 s of a 4 s loop.
jack_midiseq seq 192000 0 57 96000 >"$out/midiseq.log" 2>&1 &
pids+=($!)
wait_for "jack_lsp | grep -q '^seq:'" 10
record_app seq:out standalone-jack 8 "$out/jack-recording.wav"
"$venv/bin/python" tests/standalone/check_recording.py "$out/jack-recording.wav" 57 2.0

echo "== JACK: an MPE phrase in (two member channels, a master bend), a recording out"
"$venv/bin/python" tests/standalone/mpe_client.py mpe >"$out/mpe-client.log" 2>&1 &
pids+=($!)
wait_for "jack_lsp | grep -q '^mpe:out'" 30
record_app mpe:out standalone-mpe 9 "$out/mpe-recording.wav"
"$venv/bin/python" tests/standalone/check_mpe_recording.py "$out/mpe-recording.wav"

# What the app and the X server were doing when the editor's window did not appear.
report_no_window() {
  echo "the editor's window did not appear within $1 s:" >&2
  if kill -0 "$app_pid" 2>/dev/null; then
    echo "  the app is running; its threads (name: kernel wait channel):" >&2
    for t in /proc/"$app_pid"/task/*; do
      echo "    $(cat "$t/comm" 2>/dev/null): $(cat "$t/wchan" 2>/dev/null)" >&2
    done
    if command -v gdb >/dev/null; then
      timeout 60 gdb -p "$app_pid" -batch -ex "thread apply all bt 16" \
        >"$out/editor-backtrace.txt" 2>&1 || true
      echo "  backtraces: $out/editor-backtrace.txt" >&2
    fi
  else
    echo "  the app has exited" >&2
  fi
  if xdpyinfo -display "$display" >/dev/null 2>&1; then
    echo "  the X server answers; its windows: $(xdotool search --name . 2>/dev/null | wc -l)" >&2
  else
    echo "  the X server does not answer" >&2
  fi
}

echo "== the editor under Xvfb, played from the computer keyboard"
started=$SECONDS
"$app" -b dummy >"$out/standalone-editor.log" 2>&1 &
app_pid=$!
pids+=($app_pid)
# The first start of a fresh debug build on a loaded 2-core machine once took over 30 s.
# Xvfb runs without -noreset on purpose: it resets whenever its last client leaves (the
# JACK stage's app, each xdotool poll), which is what once kept the window from appearing
# (RELIABILITY.md); the app has to cope with it. An app that cannot open its window says
# why on stderr and exits with status 1, and the test fails at once.
window_or_exit="xdotool search --name Fulcrum || ! kill -0 $app_pid"
if ! wait_for "$window_or_exit" 120 || ! xdotool search --name Fulcrum >/dev/null 2>&1; then
  report_no_window $((SECONDS - started))
  echo "FAIL: the editor's window did not appear; the app's log:" >&2
  tail -20 "$out/standalone-editor.log" >&2 || true
  exit 1
fi
window="$(xdotool search --name Fulcrum | head -1)"
xdotool windowmove "$window" 0 0 || true
xdotool mousemove --window "$window" 600 300
sleep 2
# "H" is A of the letters' octave (C3): key 57.
xdotool keydown --window "$window" h
sleep 2.5
import -window root "$out/editor.png"
xdotool keyup --window "$window" h
sleep 0.5
alive "$app_pid" standalone-editor
colours="$(identify -format '%k' "$out/editor.png")"
spread="$(convert "$out/editor.png" -colorspace Gray -format '%[fx:standard_deviation]' info:)"
echo "screenshot $out/editor.png: $colours colours, grey-level standard deviation $spread"
if [ "$colours" -lt 64 ] || awk "BEGIN { exit !($spread < 0.05) }"; then
  echo "FAIL: the screenshot looks blank" >&2
  exit 1
fi
echo "standalone tests passed"
