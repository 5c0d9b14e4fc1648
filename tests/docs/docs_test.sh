#!/usr/bin/env bash
# CTest docs.paths_and_flags (label quick): every path and every command-line flag that the
# README, docs/ and the results' READMEs name exists. A path is a `code` span without spaces that
# holds a '/' or ends in a file extension (placeholders, globs and what a run writes, such as
# OUT/..., build/... or results/run/..., aside), or a Markdown link to a local file (relative to
# the page); it must exist in the tree. A flag is a `--word` in a code span or a code block; it
# must be one that `scooter-twin SUBCOMMAND --help` lists, or that a script under scripts/ or
# tests/ reads. And no file of the tree (CHANGELOG.md aside) dates a fact by a numbered work
# period.
#   docs_test.sh SCOOTER_TWIN PROJECT_ROOT
set -euo pipefail
BIN="$(realpath "${1:?usage: docs_test.sh SCOOTER_TWIN PROJECT_ROOT}")"
ROOT="$(realpath "${2:?usage: docs_test.sh SCOOTER_TWIN PROJECT_ROOT}")"
cd "$ROOT"
PAGES=(README.md docs/*.md results/*/README.md models/README.md)

# The flags there are: every subcommand's help (and the sweep's subcommands'), and the scripts'.
FLAGS="$("$BIN" --help 2>&1)"
for sub in $("$BIN" --help 2>&1 | sed -n '/^Subcommands:/,$p' | awk '/^  [a-z-]+ /{print $1}'); do
  FLAGS+=$'\n'"$("$BIN" "$sub" --help 2>&1 || true)"
done
for sub in plan run job merge report; do FLAGS+=$'\n'"$("$BIN" sweep "$sub" --help 2>&1 || true)"; done
FLAGS+=$'\n'"$(cat scripts/* tests/slurm/*.sh 2>/dev/null)"
# ctest's, Google Benchmark's and prlimit's own flags, named where the docs say how to run them.
FLAGS+=$'\n'"--output-on-failure --benchmark_repetitions --benchmark_filter --benchmark_min_time --fsize"

failures=0
fail() { echo "docs: $1" >&2; failures=$((failures + 1)); }

# A path-looking word that names what a run or a user writes, not a file of the tree.
generated() {
  # A placeholder in capitals (PROTOCOL, K-of-N, a benchmark's BM_ name), the tree's own capital
  # names aside.
  local plain="${1//README/}"
  plain="${plain//CHANGELOG/}"
  plain="${plain//DESIGN/}"
  plain="${plain//STYLE/}"
  [[ "$plain" =~ [A-Z]{2,}|-K-|^/ ]] && return 0
  case "$1" in
    OUT/*|DIR/*|BASE/*|NEW/*|FILE*|/tmp/*|/no/*|build*|results/run/*|results/tmp/*|~*|http*|*..*) return 0 ;;
    *'<'*|*'>'*|*'*'*|*'{'*|*'$'*|*'|'*|*'%'*|*'='*|*','*|*'('*) return 0 ;;
  esac
  return 1
}

for page in "${PAGES[@]}"; do
  [ -f "$page" ] || continue
  dir="$(dirname "$page")"
  # Code spans, one a line, outside fenced blocks.
  spans="$(awk '/^```/{fence=!fence; next} !fence' "$page" | grep -o '`[^`]*`' | tr -d '`' || true)"
  while IFS= read -r word; do
    [ -n "$word" ] || continue
    case "$word" in *' '*) continue ;; esac
    word="${word%:}"
    word="${word%%:[0-9]*}"  # file:line
    if [[ "$word" == *.* && "$word" =~ \.(md|xml|yaml|yml|cpp|hpp|sh|json|jsonl|png|urdf|csv)$ ]] ||
       [[ "$word" == */* && "$word" =~ ^[A-Za-z0-9_./-]+$ ]]; then
      generated "$word" && continue
      [[ "$word" == */* ]] || continue  # a bare file name (a run's output) is no path of the tree
      [[ "$word" =~ ^[^/]+/$ ]] && continue  # a folder named within the row or folder around it
      # As it stands, beside the page, as an include path, or a test named without its source's
      # extension.
      [ -e "$word" ] || [ -e "$dir/$word" ] || [ -e "include/$word" ] || [ -e "$word.cpp" ] ||
        fail "$page: \`$word\`: no such file or folder"
    fi
  done <<<"$spans"
  # Markdown links to local files, relative to the page.
  while IFS= read -r link; do
    [ -n "$link" ] || continue
    target="${link%%#*}"
    case "$target" in http*|mailto:*|'') continue ;; esac
    [ -e "$dir/$target" ] || fail "$page: link ($link): no such file"
  done < <(grep -o '\](\([^)]*\))' "$page" | sed 's/^](\(.*\))$/\1/' || true)
  # Flags: in code spans and in fenced code blocks.
  flags="$( (grep -o '`[^`]*`' "$page" || true; awk '/^```/{fence=!fence; next} fence' "$page") |
            grep -oE '(^|[^A-Za-z0-9_-])--[a-z][a-z0-9_-]*' | sed -E 's/^[^-]*//' | sort -u || true)"
  while IFS= read -r flag; do
    [ -n "$flag" ] || continue
    grep -qE -- "(^|[^A-Za-z0-9_-])${flag}([^A-Za-z0-9_-]|$)" <<<"$FLAGS" ||
      fail "$page: $flag: no subcommand or script takes it"
  done <<<"$flags"
done

# No file of the tree dates a fact by a numbered work period (a session or an issue named by its number):
# history is the commit messages' and CHANGELOG.md's, by date and commit.
files() { git ls-files 2>/dev/null || find . -type f -not -path './build*' -not -path './.git/*'; }
dated="$(files | grep -vE '^(CHANGELOG\.md|tests/docs/docs_test\.sh)$' |
         xargs -d '\n' grep -nIE '\b[Ss]essions? [0-9]+|\b[Ss]ession-[0-9]+|\b[Ii]ssues? #?[0-9]+|\b[Ww]ork periods? [0-9]+' 2>/dev/null || true)"
while IFS= read -r line; do
  [ -n "$line" ] && fail "$line: dates a fact by a work period (say it by commit or date)"
done <<<"$dated"

if [ "$failures" -gt 0 ]; then
  echo "docs: $failures name(s) the tree does not have" >&2
  exit 1
fi
echo "docs: every path and flag in ${#PAGES[@]} pages exists; no file dates a fact by a work period"
