# Shared by the CLI test scripts: a temporary folder removed at exit and a counted check.
#   check "description" "shell condition"; finish   (prints 'N passed, N failed', sets the code)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass + 1)); echo "ok   $1"; else fail=$((fail + 1)); echo "FAIL $1"; fi; }
finish() { echo "$pass passed, $fail failed"; [ "$fail" -eq 0 ]; }
