#!/usr/bin/env bash
# Replays the adversarial probe of the command line (issue 30; TESTING.md lists each promise):
# tests/probe.rs, one test per finding, against a release build. About 10 s once built.
set -euo pipefail
cd "$(dirname "$0")/.."
exec cargo test --release --test probe -- --test-threads 2 "$@"
