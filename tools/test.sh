#!/usr/bin/env bash
# The whole test suite: install what is missing, build, run every test.
# Usage: tools/test.sh            Release build: unit, CLI, API and browser tests
#        tools/test.sh --sanitize the same tests under AddressSanitizer + UBSan
#        tools/test.sh --fuzz     build the libFuzzer targets with clang and run each briefly
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mode=${1:-release}
"$root/tools/setup.sh" --test
# The browser tests' one npm package (playwright-core; it uses Debian's chromium, no download).
if [[ ! -d "$root/tests/web/node_modules/playwright-core" ]]; then
  (cd "$root/tests/web" && npm ci --no-audit --no-fund --silent)
fi
jobs=$(nproc)
case "$mode" in
  release|"")
    "$root/tools/build.sh" Release "$root/build"
    (cd "$root/build" && ctest --output-on-failure -j "$jobs")
    ;;
  --sanitize)
    # The benchmarks and the layers' link checks prove nothing more under the sanitizers: not built.
    # The browser tests drive the page, which no sanitizer instruments; the server they talk to
    # is the one the API tests run under the sanitizers: they run in the Release build only.
    cmake -S "$root" -B "$root/build-sanitize" -G Ninja -DCMAKE_BUILD_TYPE=Sanitize \
      -DRULELAB_BUILD_BENCHMARKS=OFF -DRULELAB_CHECK_LAYERS=OFF >/dev/null
    "$root/tools/build.sh" Sanitize "$root/build-sanitize"
    (cd "$root/build-sanitize" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --output-on-failure -j "$jobs" -LE 'no-sanitize|browser')
    ;;
  --fuzz)
    "$root/tests/fuzz/run.sh"
    ;;
  *) echo "usage: tools/test.sh [--sanitize|--fuzz]" >&2; exit 2 ;;
esac
