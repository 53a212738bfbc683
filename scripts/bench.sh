#!/usr/bin/env bash
# Every benchmark in bench/: bench/*.pl run with swipl, bench/*.py with the
# venv's Python. Results go to stdout; bench/README.md records them.
set -uo pipefail
cd "$(dirname "$0")/.."
status=0
for b in bench/bench_*.pl bench/bench_*.py; do
    [ -e "$b" ] || continue
    echo "== $b"
    case "$b" in
        *.pl) swipl -q "$b" || status=1 ;;
        *.py) .venv/bin/python "$b" || status=1 ;;
    esac
done
exit $status
