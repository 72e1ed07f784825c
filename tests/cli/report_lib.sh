# Shared by run_bad_cases.sh and run_io_errors.sh: report NAME prints PASS, or FAIL with the
# collected problems and the captured $tmp/stderr, and counts it in passed / failed. Reads the
# caller's problems array.
report() {
  local name=$1
  if [ ${#problems[@]} -eq 0 ]; then
    printf 'PASS %s\n' "$name"
    passed=$((passed + 1))
  else
    printf 'FAIL %s\n' "$name"
    local p
    for p in "${problems[@]}"; do printf '       %s\n' "$p"; done
    printf '       stderr was:\n'
    sed 's/^/         | /' "$tmp/stderr"
    failed=$((failed + 1))
  fi
}
