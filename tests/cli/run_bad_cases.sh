#!/usr/bin/env bash
# Runs `talus check` on every malformed case in a folder and checks how it fails.
#
#   tests/cli/run_bad_cases.sh TALUS_BINARY FOLDER
#
# For each FOLDER/NAME.yaml, FOLDER/NAME.expect holds the exit code on its first line and, on
# each following line, a substring that must appear in stderr (a line starting with '!' holds
# a substring that must NOT appear; blank lines are ignored). An optional FOLDER/NAME.args holds
# extra arguments of `talus check`, one a line (e.g. --set, then key.path=value). The valid case
# the bad ones are variants of, FOLDER/../base-case.yaml, must pass when present.
# Prints one line per case and a final "N passed, N failed" line; exits 1 on any failure.
set -u

if [ $# -ne 2 ]; then
  echo "usage: $0 TALUS_BINARY FOLDER" >&2
  exit 2
fi
talus=$1
folder=$2
if [ ! -x "$talus" ]; then
  echo "run_bad_cases: '$talus' is not an executable" >&2
  exit 2
fi
if [ ! -d "$folder" ]; then
  echo "run_bad_cases: '$folder' is not a folder" >&2
  exit 2
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/report_lib.sh"
passed=0
failed=0

# check NAME CASE_FILE EXPECT_FILE [ARGS_FILE]
check() {
  local name=$1 file=$2 expect=$3 argsfile=${4:-}
  local -a args=()
  if [ -n "$argsfile" ] && [ -f "$argsfile" ]; then
    mapfile -t args < "$argsfile"
  fi
  local want_code problems=()
  want_code=$(head -n 1 "$expect" | tr -d '[:space:]')
  if ! [[ "$want_code" =~ ^[0-9]+$ ]]; then
    problems+=("first line of $(basename "$expect") is not an exit code: '$want_code'")
  fi
  "$talus" check "$file" "${args[@]}" > "$tmp/stdout" 2> "$tmp/stderr" < /dev/null
  local code=$?
  if [ ${#problems[@]} -eq 0 ] && [ "$code" != "$want_code" ]; then
    problems+=("exit code $code, expected $want_code")
  fi
  local line
  while IFS= read -r line || [ -n "$line" ]; do
    line=${line%$'\r'}
    [ -z "$line" ] && continue
    if [ "${line:0:1}" = "!" ]; then
      if grep -qF -- "${line:1}" "$tmp/stderr"; then
        problems+=("stderr contains '${line:1}'")
      fi
    elif ! grep -qF -- "$line" "$tmp/stderr"; then
      problems+=("stderr lacks '$line'")
    fi
  done < <(tail -n +2 "$expect")
  report "$name"
}

base="$folder/../base-case.yaml"
if [ -f "$base" ]; then
  printf '0\n%s\n' '!error' > "$tmp/base.expect"
  check "(base-case, valid)" "$base" "$tmp/base.expect"
fi

shopt -s nullglob
cases=("$folder"/*.yaml)
if [ ${#cases[@]} -eq 0 ]; then
  echo "run_bad_cases: no *.yaml in '$folder'" >&2
  exit 1
fi
for file in "${cases[@]}"; do
  name=$(basename "$file" .yaml)
  expect="$folder/$name.expect"
  if [ ! -f "$expect" ]; then
    printf 'FAIL %s\n       no %s\n' "$name" "$name.expect"
    failed=$((failed + 1))
    continue
  fi
  check "$name" "$file" "$expect" "$folder/$name.args"
done
for expect in "$folder"/*.expect; do
  name=$(basename "$expect" .expect)
  if [ ! -f "$folder/$name.yaml" ]; then
    printf 'FAIL %s\n       %s has no %s\n' "$name" "$name.expect" "$name.yaml"
    failed=$((failed + 1))
  fi
done

printf '%d passed, %d failed\n' "$passed" "$failed"
[ "$failed" -eq 0 ]
