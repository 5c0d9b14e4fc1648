#!/usr/bin/env bash
# CTest slurm.quoting (label quick): scripts/slurm-sweep's --wrap commands, for a sweep file, an
# output folder and an executable whose paths hold spaces and quotes, parse under sh (sh -n) and
# hand the task exactly its words: the executable (a stand-in that prints its arguments) gets
# "sweep", "job", the sweep file's path and the task's index. No Slurm needed
# (SCOOTER_SLURM_DRY_RUN=1).
#   quoting_test.sh PROJECT_ROOT
set -euo pipefail
ROOT="$(realpath "${1:?usage: quoting_test.sh PROJECT_ROOT}")"
WORK="$(mktemp -d /tmp/scooter-quoting.XXXXXX)"
trap 'rm -rf "$WORK"' EXIT
DIR="$WORK/it's a \"sweep\" dir"
mkdir -p "$DIR"
FILE="$DIR/my sweep's file.yaml"
echo "out: x" > "$FILE"
OUT="$DIR/out's folder"
BIN="$DIR/fake \"scooter\" twin"
cat > "$BIN" <<STUB
#!/bin/sh
if [ "\$2" = plan ]; then printf '1 jobs, 1 runs, 1 trials; out %s\n' "\$FAKE_OUT"; exit 0; fi
for a in "\$@"; do printf '%s\n' "\$a"; done
STUB
chmod +x "$BIN"
export FAKE_OUT="$OUT"
WRAPS="$(SCOOTER_SLURM_DRY_RUN=1 SCOOTER_BIN="$BIN" "$ROOT/scripts/slurm-sweep" "$FILE")"
TASK="$(sed -n 1p <<<"$WRAPS")"
AFTER="$(sed -n 2p <<<"$WRAPS")"
for w in "$TASK" "$AFTER"; do
  sh -n -c "$w" || { echo "quoting: sh rejects: $w" >&2; exit 1; }
done
GOT="$(SLURM_ARRAY_TASK_ID=3 sh -c "$TASK")"
WANT="$(printf '%s\n' sweep job "$FILE" 3)"
[ "$GOT" = "$WANT" ] || { echo "quoting: the task got"; echo "$GOT"; echo "expected"; echo "$WANT"; exit 1; } >&2
GOT="$(sh -c "$AFTER")"
WANT="$(printf '%s\n' sweep merge "$FILE" sweep report "$OUT")"
[ "$GOT" = "$WANT" ] || { echo "quoting: the merge job got"; echo "$GOT"; echo "expected"; echo "$WANT"; exit 1; } >&2
echo "quoting: both --wrap commands hand over their paths whole"
