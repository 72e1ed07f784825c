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

# Command-line options are held to the case's own rules, and a refused run writes nothing (a
# case.resolved.yaml with time.end below time.output_interval could not be read back).
expect end-time-below-output-interval 2 "time.output_interval|after --end-time" -- \
  run "$case_file" --out "$tmp/short" --end-time 1e-6
also '[ ! -e "$tmp/short" ]' "the output folder was created"
report end-time-below-output-interval

expect output-interval-zero 2 "time.output_interval|a number > 0" -- \
  run "$case_file" --out "$tmp/zero" --output-interval 0
also '[ ! -e "$tmp/zero" ]' "the output folder was created"
report output-interval-zero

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

# A full disk. Two ways to provoke one without privileges: the file size limit (`ulimit -f`, with
# SIGXFSZ ignored so that write(2) fails with EFBIG instead of killing the process), and a
# temporary file that is a symlink to /dev/full (write(2) fails with ENOSPC). Either way: exit 3,
# a message naming the file meant, no temporary file left behind, and every file written before
# byte for byte as it was (frames, particles.pvd, series.csv, checkpoints), so a --restart goes
# on from the newest checkpoint.
limited() {  # limited KIB TALUS ARGS...: talus under a file size limit of KIB KiB
  local kib=$1
  shift
  (trap '' XFSZ; ulimit -f "$kib"; exec "$talus" "$@") > "$tmp/stdout" 2> "$tmp/stderr" < /dev/null
}
no_tmp() { [ -z "$(find "$1" -name '*.tmp')" ]; }
same_as() {  # same_as SNAPSHOT DIR FILES...: each file identical to its copy in SNAPSHOT
  local snap=$1 d=$2 f
  shift 2
  for f in "$@"; do cmp -s "$snap/$f" "$d/$f" || { echo "       $f differs" >&2; return 1; }; done
}
frames=(--output-interval 0.005 -j 1)

# The first frame (54 KiB) does not fit under a 48 KiB limit.
problems=()
limited 48 run "$case_file" --out "$tmp/fsize" "${steps[@]}" "${frames[@]}"
code=$?
[ "$code" = 3 ] || problems+=("exit code $code, expected 3")
for s in "cannot write '$tmp/fsize/particles_000000.vtu'" "$(printf 'File too large')" "ulimit -f"; do
  grep -qF -- "$s" "$tmp/stderr" || problems+=("stderr lacks '$s'")
done
also '[ ! -e "$tmp/fsize/particles_000000.vtu" ]' "a particles_000000.vtu was left"
also 'no_tmp "$tmp/fsize"' "a temporary file was left: $(find "$tmp/fsize" -name '*.tmp')"
also 'grep -q "\"status\": \"failed\"" "$tmp/fsize/run.json"' "run.json does not say failed"
report disk-full-first-frame

# A run of 40 steps (frames 0-8, checkpoints at 30 and 40), then a restart that finds the disk
# full when it writes frame 9 (step 45).
"$talus" run "$case_file" --out "$tmp/df" --max-steps 40 --checkpoint-every 10 -q "${frames[@]}" \
  > /dev/null 2>&1 || echo "run_io_errors: the run before the full disk failed" >&2
(cd "$tmp/df" && ls particles_*.vtu) > "$tmp/df.frames"
cp -a "$tmp/df" "$tmp/df.before"
kept=($(cat "$tmp/df.frames") particles.pvd series.csv checkpoints/checkpoint_000000030.bin
      checkpoints/checkpoint_000000040.bin)
ln -s /dev/full "$tmp/df/particles_000009.vtu.tmp"
expect disk-full-frame 3 "cannot write '$tmp/df/particles_000009.vtu'|No space left on device|the last complete frame: $tmp/df/particles_000008.vtu|the newest checkpoint" -- \
  run "$case_file" --out "$tmp/df" --restart --max-steps 80 --checkpoint-every 10 -q "${frames[@]}"
also '[ ! -e "$tmp/df/particles_000009.vtu" ] && [ ! -L "$tmp/df/particles_000009.vtu.tmp" ]' \
  "frame 9 or its temporary file is there"
also 'no_tmp "$tmp/df"' "a temporary file was left"
also 'same_as "$tmp/df.before" "$tmp/df" "${kept[@]}"' "a file written before the full disk changed"
also 'grep -q "\"status\": \"failed\"" "$tmp/df/run.json" && grep -q "particles_000009.vtu" "$tmp/df/run.json"' \
  "run.json does not say failed naming the file"
report disk-full-frame

# The disk full when the checkpoint of step 50 is written: the two before it stay, and frame 9
# (written at step 45) is complete and listed.
ln -s /dev/full "$tmp/df/checkpoints/checkpoint_000000050.bin.tmp"
expect disk-full-checkpoint 3 "cannot write '$tmp/df/checkpoints/checkpoint_000000050.bin'|No space left on device" -- \
  run "$case_file" --out "$tmp/df" --restart --max-steps 80 --checkpoint-every 10 -q "${frames[@]}"
also 'same_as "$tmp/df.before" "$tmp/df" checkpoints/checkpoint_000000030.bin checkpoints/checkpoint_000000040.bin' \
  "an older checkpoint changed"
also '[ "$(ls "$tmp/df/checkpoints")" = "$(printf "checkpoint_000000030.bin\ncheckpoint_000000040.bin")" ]' \
  "checkpoints/ holds $(ls "$tmp/df/checkpoints" | tr '\n' ' ')"
also 'grep -q "particles_000009.vtu" "$tmp/df/particles.pvd" && [ -s "$tmp/df/particles_000009.vtu" ]' \
  "frame 9 is not complete and listed"
also '[ "$(tail -c 1 "$tmp/df/series.csv" | od -An -c | tr -d " ")" = "\n" ]' "series.csv ends in a partial row"
also 'no_tmp "$tmp/df"' "a temporary file was left"
report disk-full-checkpoint

# With room again, --restart goes on from the newest checkpoint to the end.
expect disk-full-then-restart 0 "" -- \
  run "$case_file" --out "$tmp/df" --restart --max-steps 80 --checkpoint-every 10 -q "${frames[@]}"
also 'grep -q "\"status\": \"completed\"" "$tmp/df/run.json" && grep -q "\"steps\": 80" "$tmp/df/run.json"' \
  "run.json does not say completed at step 80"
report disk-full-then-restart

# The PVD collection (rewritten whole at each frame) and run.json (written last).
cp -a "$tmp/df.before" "$tmp/dp"
ln -s /dev/full "$tmp/dp/particles.pvd.tmp"
expect disk-full-pvd 3 "cannot write '$tmp/dp/particles.pvd'|No space left on device" -- \
  run "$case_file" --out "$tmp/dp" --restart --max-steps 80 -q "${frames[@]}"
also 'same_as "$tmp/df.before" "$tmp/dp" particles.pvd series.csv' "particles.pvd or series.csv changed"
also 'no_tmp "$tmp/dp"' "a temporary file was left"
report disk-full-pvd

mkdir -p "$tmp/dj"
ln -s /dev/full "$tmp/dj/run.json.tmp"
expect disk-full-run-json 3 "cannot write '$tmp/dj/run.json'|No space left on device" -- \
  run "$case_file" --out "$tmp/dj" --force "${steps[@]}" -j 1
also '[ ! -e "$tmp/dj/run.json" ] && no_tmp "$tmp/dj"' "a run.json or its temporary file is there"
also 'grep -q "</VTKFile>" "$tmp/dj/particles.pvd"' "the frames before are not listed in particles.pvd"
report disk-full-run-json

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
