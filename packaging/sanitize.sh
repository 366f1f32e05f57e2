#!/usr/bin/env bash
# The core tests (and the command line they drive) built with AddressSanitizer and UBSan in
# build-asan, then run: any report fails them. Leak checking is off: ITK's and VTK's singletons are
# freed by the exit, not before it.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOSTEO_SANITIZE=ON >/dev/null
cmake --build build-asan -j "$(nproc)" --target osteomesh-cli core_tests
cd build-asan
ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest -L core --output-on-failure -j "$(nproc)"
