#!/usr/bin/env bash
# The wall, at link level: none of the given static libraries references a MuJoCo (mj_*, mju_*,
# mjv_*, mjr_*, mjs_*) or OSMesa symbol. Prints each such reference with its object file and
# exits 1 if there is one. With --expect-some, the reverse (the control: the twin's library must
# show them, or the pattern has gone stale).
#   tests/wall/check_no_simulator.sh [--expect-some] LIB.a...
set -euo pipefail
expect_some=0
if [ "${1:-}" = "--expect-some" ]; then expect_some=1; shift; fi
[ $# -gt 0 ] || { echo "usage: $0 [--expect-some] LIB.a..." >&2; exit 2; }
pattern='[[:space:]]U[[:space:]]+(mj[a-z]?_[A-Za-z]|mj[a-z]{2}_[A-Za-z]|OSMesa)'
found=0
for lib in "$@"; do
  [ -f "$lib" ] || { echo "$lib: no such library" >&2; exit 2; }
  if hits=$(nm -A "$lib" 2>/dev/null | grep -E "$pattern"); then
    n=$(printf '%s\n' "$hits" | wc -l)
    found=$((found + n))
    if [ $expect_some -eq 0 ]; then
      echo "$(basename "$lib"): $n references to the simulator, e.g.:"
      printf '%s\n' "$hits" | head -5
    fi
  fi
done
if [ $expect_some -eq 1 ]; then
  [ $found -gt 0 ] && { echo "control: $found simulator references found, as expected"; exit 0; }
  echo "control: no simulator reference found in $*: the pattern no longer matches MuJoCo's symbols" >&2
  exit 1
fi
[ $found -eq 0 ] && { echo "no simulator symbol in $# libraries"; exit 0; }
exit 1
