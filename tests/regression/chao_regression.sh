#!/usr/bin/env bash
# chao_regression.sh — the regression test of issue 7: a coarse, short Chao run (the case check_chao.py names,
# at the default 34.6k particles, to its end time) through the real command line, then its crack numbers
# (scripts/validation/chao_metrics.py) against the reviewed values in check_chao.py.
# Usage: chao_regression.sh <detfrac binary> <source dir>
set -euo pipefail
bin=$1; src=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
case_name=$(/usr/bin/python3 "$src/tests/regression/check_chao.py" --case)
end=$(/usr/bin/python3 "$src/tests/regression/check_chao.py" --end)
DETFRAC_NO_PICTURES=1 "$bin" run "$src/cases/$case_name.toml" --out "$work/out" --set "time.end=\"$end\"" \
  > "$work/run.log" 2>&1 || { tail -20 "$work/run.log"; echo "FAIL: the run failed"; exit 1; }
tail -3 "$work/run.log"
/usr/bin/python3 "$src/tests/regression/check_chao.py" "$work/out"
