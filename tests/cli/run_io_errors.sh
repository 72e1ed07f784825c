#!/usr/bin/env bash
# I/O failures of `talus run` and `talus check`: each must give a clear message and its exit code
# (3 for output that cannot be written, 2 for a case file that cannot be read), never a crash.
#
#   tests/cli/run_io_errors.sh TALUS_BINARY CASE_FILE
#
# CASE_FILE is a small valid case (tests/cli/base-case.yaml); runs stop after 2 steps.
# Prints one line per check and a final "N passed, N failed" line; exits 1 on any failure.
set -u

if [ $# -ne 2 ]; then
  echo "usage: $0 TALUS_BINARY CASE_FILE" >&2
  exit 2
fi
talus=$1
case_file=$2
if [ ! -x "$talus" ] || [ ! -f "$case_file" ]; then
  echo "run_io_errors: need an executable and a case file, got '$talus' and '$case_file'" >&2
  exit 2
fi

tmp=$(mktemp -d)
trap 'chmod -R u+w "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
source "$(dirname "$0")/report_lib.sh"
passed=0
failed=0
problems=()

# expect NAME CODE 'SUBSTRING|...' -- TALUS ARGS...: runs talus, checks the exit code (CODE, or
# "nonzero") and that stderr holds every '|'-separated substring.
expect() {
  local name=$1 want=$2 subs=$3
  shift 4
  "$talus" "$@" > "$tmp/stdout" 2> "$tmp/stderr" < /dev/null
  local code=$?
  problems=()
  if [ "$want" = nonzero ]; then
    [ "$code" -ne 0 ] || problems+=("exit code 0, expected non-zero")
  elif [ "$code" != "$want" ]; then
    problems+=("exit code $code, expected $want")
  fi
  if [ "$code" -ge 128 ]; then problems+=("killed by signal $((code - 128))"); fi
  local s
  IFS='|' read -r -a parts <<< "$subs"
  for s in "${parts[@]}"; do
    [ -z "$s" ] && continue
    grep -qF -- "$s" "$tmp/stderr" || problems+=("stderr lacks '$s'")
  done
}

# also CONDITION DESCRIPTION: an extra check of the last expect.
also() {
  if ! eval "$1"; then problems+=("$2"); fi
}


skip() { printf 'SKIP %s (%s)\n' "$1" "$2"; }

steps=(--max-steps 2 -q)

# A non-empty output folder is refused without --force, and left as it was.
mkdir -p "$tmp/full"
echo keep > "$tmp/full/keep.txt"
expect nonempty-folder 3 "output folder '$tmp/full' is not empty|--force" -- \
  run "$case_file" --out "$tmp/full" "${steps[@]}"
also '[ "$(ls "$tmp/full")" = keep.txt ]' "the folder was written to"
report nonempty-folder

expect nonempty-folder-force 0 "" -- run "$case_file" --out "$tmp/full" --force "${steps[@]}"
also '[ -f "$tmp/full/run.json" ] && [ -f "$tmp/full/keep.txt" ]' "no run.json, or keep.txt removed"
report nonempty-folder-force

mkdir -p "$tmp/empty-dir"
expect empty-folder 0 "" -- run "$case_file" --out "$tmp/empty-dir" "${steps[@]}"
also '[ -f "$tmp/empty-dir/run.json" ]' "no run.json written"
report empty-folder

# The output "folder" is an existing file (non-empty, empty, with and without --force), or
# lies under one.
echo data > "$tmp/afile"
expect out-is-a-file 3 "'$tmp/afile'" -- run "$case_file" --out "$tmp/afile" "${steps[@]}"
also '[ "$(cat "$tmp/afile")" = data ]' "the file was changed"
report out-is-a-file

expect out-is-a-file-force 3 "output path '$tmp/afile' exists and is not a folder" -- \
  run "$case_file" --out "$tmp/afile" --force "${steps[@]}"
also '[ "$(cat "$tmp/afile")" = data ]' "the file was changed"
report out-is-a-file-force

: > "$tmp/empty-file"
expect out-is-an-empty-file 3 "output path '$tmp/empty-file' exists and is not a folder" -- \
  run "$case_file" --out "$tmp/empty-file" "${steps[@]}"
report out-is-an-empty-file

expect out-under-a-file 3 "cannot create output folder '$tmp/afile/sub'" -- \
  run "$case_file" --out "$tmp/afile/sub" "${steps[@]}"
report out-under-a-file

# Folders that cannot be created or written to.
if [ -d /proc/self ]; then
  expect out-under-proc 3 "cannot create output folder '/proc/talus-no-such-dir/out'" -- \
    run "$case_file" --out /proc/talus-no-such-dir/out "${steps[@]}"
  report out-under-proc
  expect out-unwritable-existing 3 "cannot create '/proc/self/" -- \
    run "$case_file" --out /proc/self --force "${steps[@]}"
  report out-unwritable-existing
else
  skip out-under-proc "no /proc"
  skip out-unwritable-existing "no /proc"
fi

if [ "$(id -u)" -ne 0 ]; then
  mkdir -p "$tmp/read-only"
  chmod 555 "$tmp/read-only"
  expect out-read-only-folder 3 "'$tmp/read-only/" -- run "$case_file" --out "$tmp/read-only" "${steps[@]}"
  report out-read-only-folder
  expect out-under-read-only-folder 3 "cannot create output folder '$tmp/read-only/sub'" -- \
    run "$case_file" --out "$tmp/read-only/sub" "${steps[@]}"
  report out-under-read-only-folder
else
  skip out-read-only-folder "running as root: permissions are not enforced"
  skip out-under-read-only-folder "running as root: permissions are not enforced"
fi

# Case files that cannot be read.
expect check-missing-case 2 "$tmp/no-such-case.yaml: cannot read the case file: no such file" -- \
  check "$tmp/no-such-case.yaml"
report check-missing-case

expect check-folder-as-case 2 "$tmp/full: cannot read the case file: not a regular file" -- \
  check "$tmp/full"
report check-folder-as-case

# `talus run` checks the case path on the command line (CLI11); any failure must name it.
expect run-missing-case nonzero "no-such-case.yaml" -- run "$tmp/no-such-case.yaml" --out "$tmp/o" -q
also '[ ! -e "$tmp/o" ]' "an output folder was created for a missing case"
report run-missing-case

printf '%d passed, %d failed\n' "$passed" "$failed"
[ "$failed" -eq 0 ]
