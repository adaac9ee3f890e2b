#!/usr/bin/env bash
# Builds the plugin bundles and tests them in two real hosts:
#   - CLAP: tests/clap-host (clack-host) loads the debug bundle built with
#     `assert_process_allocs` (an allocation in process() aborts the test run);
#   - VST3: tests/vst3-host (the `vst3` bindings) plays note expressions, which
#     pedalboard cannot send, and unloads the module under a thread that played it; pedalboard (PyPI, JUCE-based) in a venv runs
#     tests/vst3/test_vst3.py.
# Needs: the Rust toolchain, python3 with the venv module (Debian: python3-venv), and
# network access to crates.io and PyPI. No other Debian package.
# The bundles land in "${CARGO_TARGET_DIR:-target}/bundled/". Set
# FULCRUM_VENV to reuse a venv (default: a fresh one under the target directory).
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-$PWD/target}"
export CARGO_TARGET_DIR="$target"

echo "== bundle (debug, assert_process_allocs)"
cargo xtask bundle fulcrum-plugin --features assert_process_allocs
test -f "$target/bundled/Fulcrum.clap"
test -d "$target/bundled/Fulcrum.vst3"

echo "== CLAP host tests (clack-host)"
# Its own workspace and target directory: the root workspace never builds clack-host.
FULCRUM_CLAP="$target/bundled/Fulcrum.clap" CARGO_TARGET_DIR="$target/clap-host" \
  cargo test --manifest-path tests/clap-host/Cargo.toml -- --test-threads 2 --nocapture

echo "== VST3 note expressions and unloading (tests/vst3-host)"
FULCRUM_VST3="$target/bundled/Fulcrum.vst3" CARGO_TARGET_DIR="$target/vst3-host" \
  cargo test --manifest-path tests/vst3-host/Cargo.toml -- --test-threads 2 --nocapture

echo "== VST3 host tests (pedalboard)"
venv="${FULCRUM_VENV:-$target/plugin-venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check pedalboard pytest numpy
FULCRUM_VST3="$target/bundled/Fulcrum.vst3" "$venv/bin/python" -m pytest -q -s tests/vst3
echo "plugin tests passed"
