#!/usr/bin/env bash
# tsan.sh [BUILD_DIR]: builds the engine tests with ThreadSanitizer and runs the
# threaded ones on the std::thread scheduler (tests/thread_pool.h); exits
# non-zero on any report. oneTBB is left out: Debian's libtbb is not built with
# TSan, so its synchronisation is invisible to it and every task would report.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh
build=${1:-build-tsan}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOBSCURA_TSAN=ON -DOBSCURA_BUILD_TOOLS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target obscura_engine_tests
TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1" \
  "$build/tests/obscura_engine_tests" --gtest_filter='Threading.*:Api.*' --gtest_brief=1
echo "tsan: no reports"
