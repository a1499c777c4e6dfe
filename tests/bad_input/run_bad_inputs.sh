#!/usr/bin/env bash
# Runs aedem on every malformed case in this folder. Each must exit with code
# 1 (no crash, no hang: a 60 s timeout) and print every "# expect:" substring
# (file:line:column, the key, the reason).
# Usage: run_bad_inputs.sh path/to/aedem
set -u
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
cd "$here"
total=0 passed=0
for case in *.toml; do
    total=$((total + 1))
    tmp=$(mktemp -d)
    command=$(sed -n 's/^# command: //p' "$case")
    [ -n "$command" ] || command="validate"
    command=${command//@TMP@/$tmp}
    if grep -q '^# setup: existing-results' "$case"; then touch "$tmp/results.h5"; fi
    if grep -q '^# setup: garbage-checkpoint' "$case"; then
        touch "$tmp/results.h5"; head -c 3000 /dev/urandom > "$tmp/checkpoint.h5"
    fi
    if grep -q '^# setup: text-checkpoint' "$case"; then
        touch "$tmp/results.h5"; cp "$case" "$tmp/checkpoint.h5"
    fi
    raw=$(sed -n 's/^# raw-command: //p' "$case")
    if [ -n "$raw" ]; then
        # a command that takes no case file (resume, plot); the .toml only describes it
        raw=${raw//@TMP@/$tmp}
        # shellcheck disable=SC2086
        timeout 60 "$bin" $raw >"$tmp/stdout" 2>"$tmp/stderr"
    else
        read -r sub rest <<<"$command"
        # shellcheck disable=SC2086
        timeout 60 "$bin" $sub "$case" $rest >"$tmp/stdout" 2>"$tmp/stderr"
    fi
    code=$?
    ok=1
    if [ "$code" -ne 1 ]; then
        echo "FAIL $case: exit code $code, expected 1"; ok=0
    fi
    while IFS= read -r want; do
        if ! grep -qF -- "$want" "$tmp/stderr"; then
            echo "FAIL $case: message lacks '$want'"; ok=0
        fi
    done < <(sed -n 's/^# expect: //p' "$case")
    if [ $ok -eq 1 ]; then passed=$((passed + 1)); else sed 's/^/    /' "$tmp/stderr"; fi
    rm -rf "$tmp"
done
echo "bad inputs: $total tried, $passed gave exit code 1 with the expected file:line and key, $((total - passed)) failed"
[ "$passed" -eq "$total" ]
