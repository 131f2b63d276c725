#!/bin/sh
# Two runs on one output (app/cli_checks.cpp, lock_output): while another process holds the
# output's lock, `clastic dem run -o OUT` stops at once (exit 1) naming OUT and the lock, and
# writes nothing; once the holder is gone the same command runs and leaves no lock file.
# Usage: output_lock.sh CLASTIC SCENE WORK
set -u
exe="$1"; scene="$2"; work="$3"
rm -rf "$work" && mkdir -p "$work/out" || exit 1
lock="$work/out/.x.h5.lock"
# The holder: flock keeps the lock itself (-o: not in sleep), its output away from ctest's pipe.
flock -o "$lock" sleep 60 >/dev/null 2>&1 &
holder=$!
sleep 0.5
msg=$("$exe" dem run "$scene" -q -o "$work/out/x.h5" 2>&1)
rc=$?
pkill -P "$holder" sleep 2>/dev/null
kill "$holder" 2>/dev/null
wait "$holder" 2>/dev/null
fail=0
[ "$rc" -eq 1 ] || { echo "held lock: exit $rc, expected 1"; fail=1; }
case "$msg" in
  *"out/x.h5: another clastic run is writing this record (-o) (its lock "*".x.h5.lock is held)"*) ;;
  *) echo "held lock: message was: $msg"; fail=1 ;;
esac
[ ! -e "$work/out/x.h5" ] || { echo "held lock: a record was written"; fail=1; }
"$exe" dem run "$scene" -q -o "$work/out/x.h5" || { echo "free lock: the run failed"; fail=1; }
[ -e "$work/out/x.h5" ] || { echo "free lock: no record"; fail=1; }
[ ! -e "$lock" ] || { echo "free lock: the lock file was left"; fail=1; }
[ "$fail" -eq 0 ] && echo "output lock: refused while held, ran and cleaned up once free"
exit "$fail"
