#!/usr/bin/env bash
# CTest slurm.sweep (label slurm): a single-node Slurm on this machine (single_node.sh), a
# two-shard isolation sweep of two trials through scripts/slurm-sweep, waited for; the merged
# attempts must be the unsharded run's (the wall-clock compute_s fields aside). Stops the daemons
# it started, whatever happens.
#   slurm_sweep_test.sh SCOOTER_TWIN PROJECT_ROOT
set -euo pipefail
BIN="$(realpath "${1:?usage: slurm_sweep_test.sh SCOOTER_TWIN PROJECT_ROOT}")"
ROOT="$(realpath "${2:?usage: slurm_sweep_test.sh SCOOTER_TWIN PROJECT_ROOT}")"
HERE="$(cd "$(dirname "$0")" && pwd)"
WORK="$(mktemp -d /tmp/scooter-slurm-test.XXXXXX)"
trap '"$HERE/single_node.sh" stop "$WORK/slurm" || true; rm -rf "$WORK"' EXIT
"$HERE/single_node.sh" start "$WORK/slurm"
export SLURM_CONF="$WORK/slurm/slurm.conf"
cat > "$WORK/sweep.yaml" <<YAML
out: $WORK/out
protocols:
  isolation: {trials: 2}
seeds: [7]
params:
  stack: $ROOT/params/stack.yaml
trials_per_shard: 1
YAML
start=$(date +%s)
SCOOTER_BIN="$BIN" "$ROOT/scripts/slurm-sweep" "$WORK/sweep.yaml"
read -r ARRAY MERGE < "$WORK/out/slurm/jobs"
state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
reason() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*Reason=\([^ ]*\).*/\1/p' | head -n 1; }
for _ in $(seq 900); do
  s="$(state "$MERGE")"
  case "$s" in
    COMPLETED) break ;;
    FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY)
      echo "slurm.sweep: the merge job $MERGE ended $s" >&2; cat "$WORK"/out/slurm/*.log >&2; exit 1 ;;
  esac
  if [ "$(reason "$MERGE")" = DependencyNeverSatisfied ]; then
    echo "slurm.sweep: the array job $ARRAY failed" >&2; cat "$WORK"/out/slurm/*.log >&2; exit 1
  fi
  sleep 1
done
[ "$(state "$MERGE")" = COMPLETED ] || { echo "slurm.sweep: not done in 900 s" >&2; squeue >&2; exit 1; }
echo "slurm.sweep: the sweep ran through Slurm in $(( $(date +%s) - start )) s"
MERGED="$WORK/out/isolation/stack/seed-7"
[ -s "$MERGED/attempts.jsonl" ] || { echo "slurm.sweep: nothing merged in $MERGED" >&2; exit 1; }
[ -s "$WORK/out/sweep.md" ] || { echo "slurm.sweep: no sweep report" >&2; exit 1; }
"$BIN" run isolation --trials 2 --seed 7 --jobs 2 --out "$WORK/whole" > /dev/null
strip() { sed -E 's/"[a-z_]*compute_s":[^,}]*,?//g; s/,}/}/g' "$1"; }
if ! diff <(strip "$WORK/whole/attempts.jsonl") <(strip "$MERGED/attempts.jsonl") > "$WORK/diff"; then
  echo "slurm.sweep: the merged sweep differs from the unsharded run:" >&2
  head -c 4000 "$WORK/diff" >&2
  exit 1
fi
echo "slurm.sweep: merged = unsharded ($(wc -l < "$MERGED/attempts.jsonl") attempts)"
