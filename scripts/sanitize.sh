#!/usr/bin/env bash
# Builds gaitproof with AddressSanitizer and UndefinedBehaviorSanitizer (gcc, -O1) in
# build-asan/ and runs the test suite there; builds the libFuzzer targets (fuzz/, clang) in
# build-fuzz/ and runs each over its committed corpus and for 10 s more (the "fuzz" label).
#
#   scripts/sanitize.sh            # build + every test
#   scripts/sanitize.sh -L fast    # extra arguments go to ctest
#
# Any sanitizer report fails the test that triggered it (halt_on_error, no recovery). Leaks
# inside Open MPI's own libraries are suppressed (scripts/lsan.supp); none of ours are.
set -euo pipefail
cd "$(dirname "$0")/.."
# The wall time of each stage, printed last (a log's tail then says where the time went).
marks=()
mark() { marks+=("$(printf '%5d s  %s' "$SECONDS" "$1")"); }
trap 'echo "== scripts/sanitize.sh, seconds since start at the end of each stage"; for m in "${marks[@]+"${marks[@]}"}"; do echo "$m"; done' EXIT
bash scripts/setup.sh
mark "setup"
# The suite: gcc (the compiler of the default build), -O1 with AddressSanitizer and
# UndefinedBehaviorSanitizer, in build-asan/.
# EIGEN_MALLOC_ALREADY_ALIGNED=1: under __SANITIZE_ADDRESS__ Eigen stops trusting glibc's
# 16-byte malloc alignment and offsets its blocks by hand, while prebuilt libraries built without
# the sanitizer (pagmo's CMA-ES) free the same Eigen objects with plain free: ASan reports a bad
# free. Eigen's plain malloc/free on both sides matches the Release build.
SAN="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
# -g1: line tables only, enough for every sanitizer report's file:line stack; full debug
# information took 40 % more compile time (6.1 s against 4.4 s on tests/cli/envelope_cli_test.cc).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_C_FLAGS="$SAN" -DCMAKE_CXX_FLAGS="$SAN" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_SHARED_LINKER_FLAGS="$SAN" \
  -DGAITPROOF_WERROR=OFF -DGAITPROOF_BUILD_BENCH=OFF -DGAITPROOF_PYTHON=OFF \
  > build-asan.configure.log 2>&1 || { cat build-asan.configure.log; exit 1; }
rm -f build-asan.configure.log
cmake --build build-asan -j"$(nproc)"
mark "sanitized build"
# The fuzz targets: clang with libFuzzer, the same sanitizers and coverage instrumentation of
# every library they call, in build-fuzz/ (only the fuzz targets and what they link are built).
FUZZ="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCMAKE_C_FLAGS="$FUZZ" -DCMAKE_CXX_FLAGS="$FUZZ" \
  -DCMAKE_EXE_LINKER_FLAGS="$FUZZ" -DCMAKE_SHARED_LINKER_FLAGS="$FUZZ" \
  -DGAITPROOF_WERROR=OFF -DGAITPROOF_BUILD_BENCH=OFF -DGAITPROOF_FUZZ=ON -DGAITPROOF_PYTHON=OFF \
  > build-fuzz.configure.log 2>&1 || { cat build-fuzz.configure.log; exit 1; }
rm -f build-fuzz.configure.log
cmake --build build-fuzz -j"$(nproc)" --target fuzz_campaign fuzz_robot_spec fuzz_requirements fuzz_urdf \
  fuzz_baseline fuzz_results_db fuzz_formula fuzz_options
mark "fuzz build"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
# Open MPI's shared-memory transport and ASan's shadow memory disagree on some machines;
# the TCP/self transports keep the MPI test meaningful under the sanitizers.
export OMPI_MCA_btl="self,tcp"
# Both runs always run; the script fails if either does.
status=0
(cd build-fuzz && ctest --output-on-failure -j"$(nproc)" -L fuzz) || status=1
mark "fuzz tests"
# The browser tests drive Chromium over pages the Release suite already checks (the page's
# writer runs under the sanitizers in the report tests); the Python module is not built here (a
# sanitized extension cannot load into an unsanitized interpreter).
# Four tests repeat, many times over, what the rest of the sanitized suite runs once each; they
# are the Release suite's and stay out of this run (there the coverage study took 96 s and
# nightly.sh 102 s): the shipped campaigns each mutated (every refusal path
# is also fuzzed), twenty runs racing for one folder, two nights of scripts/nightly.sh, and the
# rare-event estimators' coverage over 100 seeds (each estimator also runs sanitized in its own
# tests).
LONG_E2E='shipped campaign, mutated|two runs into one folder, 20 times|nightly.sh at its smallest budget|Coverage at p = 1e-4 over 100 seeds'
(cd build-asan && ctest --output-on-failure -j"$(nproc)" -LE 'mpi|browser' -E "$LONG_E2E" "$@") || status=1
mark "sanitized suite"
# The MPI tests without leak detection: Open MPI unloads its plugins at MPI_Finalize, so the
# leak checker sees their allocations as "<unknown module>", which no suppression can name.
# Memory errors are still reported.
(cd build-asan && ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --output-on-failure -j"$(nproc)" -L mpi "$@") || status=1
mark "sanitized MPI tests"
exit "$status"
