#!/usr/bin/env bash
# Replays tests/tools/cli_cases.tsv against a built mscale: each line is an expected exit code,
# a TAB and the arguments (shell-quoted; @TMP@ a fresh folder shared by the lines, in order,
# @SRC@ the source tree, @DATA@ ../shared/data). The table was recorded from the CLI before its
# move to CLI11, so a difference is a change of the contract (DESIGN §5), not a detail.
#   cli_cases.sh MSCALE TSV SRC DATA          check every line, report each difference
#   cli_cases.sh --record MSCALE TSV SRC DATA print the table with the codes this binary gives
set -u
record=0
if [ "${1:-}" = "--record" ]; then record=1; shift; fi
bin=$1 table=$2 src=$3 data=$4
tmp=$(mktemp -d /tmp/mscale-cli-cases.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
failed=0 ran=0 skipped=0
while IFS= read -r line || [ -n "$line" ]; do
  if [ -z "$line" ] || [ "${line:0:1}" = "#" ]; then
    [ $record = 1 ] && printf '%s\n' "$line"
    continue
  fi
  want=${line%%$'\t'*} args=${line#*$'\t'}
  if [[ $args == *@DATA@* ]] && [ ! -d "$data" ]; then
    skipped=$((skipped + 1))
    [ $record = 1 ] && printf '%s\n' "$line"
    continue
  fi
  expanded=${args//@TMP@/$tmp}
  expanded=${expanded//@SRC@/$src}
  expanded=${expanded//@DATA@/$data}
  eval "set -- $expanded"
  "$bin" "$@" >"$tmp/.out" 2>"$tmp/.err" </dev/null
  got=$?
  ran=$((ran + 1))
  if [ $record = 1 ]; then
    printf '%s\t%s\n' "$got" "$args"
  elif [ "$got" != "$want" ]; then
    failed=$((failed + 1))
    echo "FAIL: mscale $args: exit $got, expected $want"
    sed 's/^/  stderr: /' "$tmp/.err" | head -5
  fi
done <"$table"
[ $record = 1 ] && exit 0
echo "$ran cases, $failed different, $skipped skipped (no $data)"
[ $failed = 0 ]
