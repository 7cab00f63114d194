#!/usr/bin/env bash
# The sanitizer and fuzzing step of scripts/test: builds the ROS-free libraries,
# their unit tests and the libFuzzer targets of cmake/fuzz.cmake with clang under
# AddressSanitizer + UndefinedBehaviorSanitizer in $APE_WS/sanitize (a build of its own, not
# the catkin workspace), then
#   (a) runs the unit tests (halt on the first error, UB included) with gtest XML into
#       $APE_WS/build/test_results/sanitizers/, and
#   (b) runs each fuzz target for a fixed time and seed from its seed corpus, each as one
#       JUnit test case in the same folder (pass: no crash, leak, timeout or out-of-memory;
#       failure: the sanitizer's summary and the path of the reproducer).
# Before anything runs it writes the list of the files the run must leave in that folder
# (expected.txt: each unit test's NAME.xml and its exit status NAME.exit, each fuzz target's
# NAME.xml), so that a result never written (a run killed, a script that died) is a failure.
# scripts/count_results.py counts both with the other results (--sanitizer-manifest). Exits 0
# even when a test fails (the counting says so); non-zero only when the build fails.
#
#   scripts/test_sanitizers.sh                         everything, as scripts/test runs it
#   scripts/test_sanitizers.sh --fuzz-only -t 180 fuzz_scene     one target for 3 minutes
#
# Options: -t SECONDS per fuzz target (default 20, or $APE_FUZZ_SECONDS); --fuzz-only (no unit
# tests); --tests-only (no fuzzing); --keep-corpus (go on from the inputs found before instead
# of starting from the seeds alone); target names: only those (default all).
# To reproduce a finding: $APE_WS/sanitize/build/devel/lib/active_pose_estimation/<target> <file>
# (or the path printed in the failure message).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

fuzz_seconds="${APE_FUZZ_SECONDS:-20}"
run_tests=1
run_fuzz=1
keep_corpus=0
only=()
while [ $# -gt 0 ]; do
  case "$1" in
    -t) fuzz_seconds="$2"; shift 2 ;;
    --fuzz-only) run_tests=0; shift ;;
    --tests-only) run_fuzz=0; shift ;;
    --keep-corpus) keep_corpus=1; shift ;;
    -h|--help) sed -n '2,25p' "${BASH_SOURCE[0]}"; exit 0 ;;
    fuzz_*) only+=("$1"); shift ;;
    *) echo "test_sanitizers.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

san="$APE_WS/sanitize"
build="$san/build"
results="$APE_WS/build/test_results/sanitizers"
mkdir -p "$build" "$results"
start_s=$SECONDS

# The ROS-free unit tests (test_experiment_tool runs ape_experiment as a subprocess: its code is
# what test_core and test_search cover, and building the tool adds minutes), with the gtest
# filter of the cases they run under the sanitizers (a test not listed: all). Left out are the
# whole-episode statistics (many planned episodes; measured under ASan on a loaded 2-core machine: covering
# the grid 213 s, every letter 21 s, every pose 72 s, hand-off vs prior > 4 min, ICP 20 s,
# the reference-camera sweep 132 s). Their code runs in the short cases too.
declare -A filters=(
  [test_search]="-Planner.CoversTheGridWellEnoughToFindAnUprightIAnywhere:Planner.FindsEveryShippedLetterInAFixedScene"
  [test_pose]="-PoseModel.EstimatesEveryShippedLetterFlatAndUpright:PoseModel.HandOffNeedsFewerStepsThanAUniformPrior"
  [test_perception]="-Perception.GridObservationMatchesTheTruthAtTheReferenceCamera:Perception.IcpRecoversAKnownOffsetOfTheModelCloud"
)
tests=(test_core test_pomcp test_search test_pose test_hierarchy test_sim test_perception test_camera_model)
targets=(fuzz_objects fuzz_scene fuzz_config fuzz_sensor fuzz_belief fuzz_image fuzz_cloud)
[ ${#only[@]} -gt 0 ] && targets=("${only[@]}")

# -O1: a fifth of -O2's compile time here, and ASan's reports keep their lines. fuzzer-no-link:
# coverage for libFuzzer in the libraries (the unit tests run with it too, unused).
flags="-O1 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link"
if [ ! -f "$build/CMakeCache.txt" ]; then
  ape_log "sanitizers: configuring the clang build in $build"
  (cd "$build" && CC=clang CXX=clang++ cmake "$APE_ROOT" \
      -DCMAKE_BUILD_TYPE=None -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON \
      -DAPE_BUILD_NODES=OFF -DAPE_FUZZ=ON > "$san/configure.log" 2>&1) || {
    tail -n 40 "$san/configure.log" >&2
    rm -f "$build/CMakeCache.txt"
    ape_log "sanitizers: configure failed; the whole log is $san/configure.log"
    exit 1
  }
fi
make_targets=()
[ $run_tests -eq 1 ] && make_targets+=(ape_sanitize_tests)
[ $run_fuzz -eq 1 ] && make_targets+=(ape_fuzz_all)
ape_log "sanitizers: building ${make_targets[*]}"
# cmake_check_build_system first: it re-runs cmake when a CMake file changed, so that a new
# target's name is known to make.
(make -C "$build" cmake_check_build_system && make -C "$build" -j2 "${make_targets[@]}") \
    > "$san/build.log" 2>&1 || {
  { grep -E 'error:' "$san/build.log" | head -n 30; tail -n 15 "$san/build.log"; } >&2
  ape_log "sanitizers: build failed; the whole log is $san/build.log"
  exit 1
}
ape_log "sanitizers: built in $((SECONDS - start_s)) s"
bin="$build/devel/lib/active_pose_estimation"

# The files this run must leave, written before anything runs (scripts/count_results.py
# --sanitizer-manifest): a missing one is a failure, not a result that silently disappears.
expected="$results/expected.txt"
{
  if [ $run_tests -eq 1 ]; then
    for t in "${tests[@]}"; do printf '%s.xml\n%s.exit\n' "$t" "$t"; done
  fi
  if [ $run_fuzz -eq 1 ]; then
    for t in "${targets[@]}"; do printf '%s.xml\n' "$t"; done
  fi
} > "$expected"

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$APE_ROOT/test/fuzz/lsan.supp:print_suppressions=0"

# One JUnit file with one test case: junit FILE CLASS NAME SECONDS [FAILURE-MESSAGE [DETAILS-FILE]]
junit() {
  /usr/bin/python3 - "$@" <<'EOF'
import re
import sys
from xml.sax.saxutils import quoteattr, escape as xml_escape
def escape(text):  # and the control characters XML cannot hold (a crash may print input bytes)
    return xml_escape(re.sub(r"[\x00-\x08\x0b\x0c\x0e-\x1f]", "?", text))
path, cls, name, secs = sys.argv[1:5]
msg = sys.argv[5] if len(sys.argv) > 5 else ""
details = ""
if len(sys.argv) > 6:
    with open(sys.argv[6], errors="replace") as f:
        details = f.read()[-20000:]
msg = re.sub(r"[\x00-\x1f]", "?", msg)
fail = f"<failure message={quoteattr(msg)}>{escape(details)}</failure>" if msg else ""
out = f"<system-out>{escape(details)}</system-out>" if details and not msg else ""
with open(path, "w") as f:
    f.write('<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<testsuite name={quoteattr(cls)} tests="1" failures="{1 if msg else 0}">'
            f'<testcase classname={quoteattr(cls)} name={quoteattr(name)} time="{secs}">'
            f'{fail}{out}</testcase></testsuite>\n')
EOF
}

# ------------------------------------------------------------------ (a) unit tests
if [ $run_tests -eq 1 ]; then
  for t in "${tests[@]}"; do
    xml="$results/$t.xml"
    log="$san/$t.log"
    rm -f "$xml" "$results/$t.exit" "$results/$t.sanitizer.xml"
    t0=$SECONDS
    rc=0
    "$bin/$t" --gtest_filter="${filters[$t]:-*}" --gtest_output="xml:$xml" > "$log" 2>&1 || rc=$?
    echo "$rc" > "$results/$t.exit"
    ape_log "sanitizers: $t exit $rc in $((SECONDS - t0)) s"
    if [ $rc -ne 0 ]; then
      summary=$(grep -m1 -E '^SUMMARY: |runtime error:|ERROR: (Address|Leak)Sanitizer' "$log" || true)
      # Any non-zero exit is a failure. A failing case in the XML explains it (gtest exits 1);
      # else this case says why: a sanitizer report (which ends the process: the cases until
      # then may be in the XML or not), or an exit after passing results. With no XML at all
      # it stands in the XML's place.
      if [ -n "$summary" ] || [ ! -s "$xml" ] || ! grep -q '<failure' "$xml"; then
        case_xml="$results/$t.sanitizer.xml"
        [ -s "$xml" ] || case_xml="$xml"
        junit "$case_xml" "sanitizers.$t" "clean_exit" "$((SECONDS - t0))" \
          "${summary:-exit code $rc} (log: $log)" "$log"
        tail -n 30 "$log" >&2
      fi
    fi
  done
fi

# ------------------------------------------------------------------ (b) fuzzing
# Fixed seed and time; 2 targets at a time (2 cores). A run fails on a crash (sanitizer
# report, uncaught exception, failed check), a leak, an input slower than -timeout seconds or
# one using more than -rss_limit_mb.
fuzz_one() {
  local t="$1" dir="$san/fuzz/$1"
  local corpus="$dir/corpus" seeds="$dir/seeds" log="$dir/fuzz.log"
  mkdir -p "$dir"
  [ $keep_corpus -eq 1 ] || rm -rf "$corpus"
  rm -rf "$seeds" "$dir"/crash-* "$dir"/leak-* "$dir"/timeout-* "$dir"/oom-*
  mkdir -p "$corpus" "$seeds"
  local name="${t#fuzz_}"
  case "$name" in
    objects) cp "$APE_ROOT/config/objects.yaml" "$APE_ROOT/test/data/"*.yaml "$seeds/" ;;
    scene) cp "$APE_ROOT/config/scenes/"*.yaml "$seeds/" ;;
    config) cp "$APE_ROOT/config/ape.yaml" "$seeds/" ;;
    sensor) cp "$APE_ROOT/config/sensors/"*.yaml "$seeds/" ;;
    *) cp "$san/generated/$name/"* "$seeds/" ;;  # written once, below, before any target runs
  esac
  [ -d "$APE_ROOT/test/fuzz/corpus/$name" ] && cp "$APE_ROOT/test/fuzz/corpus/$name/"* "$seeds/"
  local t0=$SECONDS rc=0
  (cd "$dir" && "$bin/$t" -max_total_time="$fuzz_seconds" -seed=1 -timeout=10 \
      -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
      -artifact_prefix="$dir/" "$corpus" "$seeds" > "$log" 2>&1) || rc=$?
  local secs=$((SECONDS - t0))
  local execs
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  local what="${execs:-?} executions in $secs s"
  if [ $rc -eq 0 ]; then
    echo "$what ($(ls "$corpus" | wc -l) new inputs in $corpus)" > "$dir/summary.txt"
    junit "$results/$t.xml" "fuzz" "$t" "$secs" "" "$dir/summary.txt"
  else
    local summary artifact
    summary=$(grep -m1 -E '^SUMMARY: |runtime error:|ERROR: libFuzzer|check failed|terminate called' "$log" || true)
    artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
    what="$what, exit $rc: ${summary:-see $log}; reproducer: ${artifact:-none} (run: $bin/$t ${artifact:-<file>})"
    junit "$results/$t.xml" "fuzz" "$t" "$secs" "$what" "$log"
  fi
  echo "$t: $what"
}

if [ $run_fuzz -eq 1 ]; then
  ape_log "sanitizers: fuzzing ${targets[*]}, $fuzz_seconds s each, 2 at a time"
  # The message targets' seeds (all three sets at once), before two targets run side by side:
  # each writing them again raced with the other's copy.
  "$bin/fuzz_seeds" "$san/generated" > /dev/null || { echo "sanitizers: fuzz_seeds failed" >&2; exit 1; }
  pids=()
  for t in "${targets[@]}"; do
    fuzz_one "$t" > "$san/$t.result" 2>&1 &
    pids+=($!)
    if [ ${#pids[@]} -ge 2 ]; then
      wait "${pids[0]}" || true
      pids=("${pids[@]:1}")
    fi
  done
  for p in "${pids[@]}"; do wait "$p" || true; done
  for t in "${targets[@]}"; do cat "$san/$t.result" >&2; done
fi
ape_log "sanitizers: done in $((SECONDS - start_s)) s"
