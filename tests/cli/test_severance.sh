#!/usr/bin/env bash
# test_severance.sh — the severance times of summary.json (fracture.severed_time_s, run/pipeline.cpp
# SeveranceTimes) against the wave arrival of a pulled tube, and across a restart:
#  * a free Al tube, 60 mm long, pulled at its downstream end at 13 m/s (ramp 1 µs), threshold σ0: the pull's
#    wave (0.65 σ0) breaks nothing on its way; at the upstream end it reflects and doubles past σ0, and one
#    ring cracks there (the verification test Fracture.PulledTubeSeversCircumferentially). So the tube cannot
#    come apart before any wave could reach that end, L / c_d = 9.79 µs (c_d = √((λ+2μ)/ρ) = 6.13 km/s, the
#    fastest signal of the solid), and it must have come apart within 3 µs of the bar wave's arrival,
#    L / c_0 + ramp = 12.9 µs (c_0 = √(E/ρ) = 5.04 km/s); the time is that of the first output frame found
#    severed, so it lies within one output interval (0.5 µs) after the event;
#  * a run split before the severance and one split after it, each continued with --restart, report the same
#    time as the run in one go (bit for bit: the checkpoint carries it);
#  * a run that ends before the severance reports severed false and severed_time_s null.
# Usage: test_severance.sh <detfrac binary> <source dir>
set -u
bin=$(realpath "$1")
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cd "$work"
export DETFRAC_NO_PICTURES=1
fail=0
printf '[case]\nname = "pulled"\n' > pulled.toml
S=(--threads 1 --set 'tube.length="60 mm"' --set 'tube.ends="free"' --set notch.enabled=false
   --set 'particles.spacing="1.5 mm"' --set 'boundary.downstream_velocity="13 m/s"' --set 'boundary.ramp="1 us"'
   --set fracture.enabled=true --set fracture.threshold_factor=1 --set 'output.interval="0.5 us"' --set 'probe=[]')
run() { "$bin" run pulled.toml "${S[@]}" "$@" >log.txt 2>&1; }
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; cat log.txt; fail=1; fi; }
field() { /usr/bin/python3 -c "import json,sys; v=json.load(open(sys.argv[1]))['fracture'].get(sys.argv[2]); print('null' if v is None else repr(v))" "$1" "$2"; }

run --out whole --set 'time.end="20 us"'; check '[ $? -eq 0 ]' "run in one go to 20 us"
t=$(field whole/summary.json severed_time_s)
check '[ "$(field whole/summary.json severed)" = True ]' "the pulled tube severs"
check "/usr/bin/python3 -c 'import sys; t=float(sys.argv[1]); sys.exit(not (9.79e-6 <= t <= 12.9e-6 + 3e-6 + 0.5e-6))' '$t'" \
  "severed at $t s: after the fastest wave could reach the held end (9.79 us), within 3 us of the bar wave (12.9 us)"
check 'grep -q "severed end to end by t = " log.txt' "the log says when"
check '[ "$(field whole/summary.json severed_upstream_time_s)" = null ]' "no notch: no side times"

run --out early --set 'time.end="8 us"'; check '[ $? -eq 0 ]' "run to 8 us"
check '[ "$(field early/summary.json severed)" = False ] && [ "$(field early/summary.json severed_time_s)" = null ]' \
  "not severed by 8 us: severed false, time null"

for split in 8 16; do
  run --out split$split --set "time.end=\"$split us\""; check '[ $? -eq 0 ]' "first leg to $split us"
  run --out split$split --set 'time.end="20 us"' --restart; check '[ $? -eq 0 ] && grep -q "restart from" log.txt' "--restart from $split us"
  check "[ '$t' != null ] && [ -n '$t' ] && [ \"\$(field split$split/summary.json severed_time_s)\" = '$t' ]" "split at $split us: the same severance time ($(field split$split/summary.json severed_time_s))"
done
exit $fail
