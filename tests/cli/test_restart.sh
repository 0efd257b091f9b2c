#!/usr/bin/env bash
# test_restart.sh — checkpoint/restart (io/checkpoint.*, `detfrac run --restart`) against an exact identity:
# a run stopped and continued gives the same numbers, bit for bit, as the same run made in one go. The case
# is a small notched tube of thermo-viscoplastic Al under a static pressure that cracks it from 57 µs, with
# cohesive ties, mass scaling and a scattered threshold (fracture.threshold_scatter 0.1: the strengths are
# a hash, not a state, and must come back the same), so the checkpoint carries every kind of state (material, links, rebuilt
# shape functions, ties, added mass). Checked:
#  * venting on (load.venting, vent times rebuilt on restart from the separated links);
#  * a run to 59 µs (after the first breaks), continued with --restart to 70 µs: history.csv (every step's
#    energies and broken links) and crack_map.csv equal those of one run to 70 µs, and ligament_history.csv
#    holds every row of it (and one more, the first leg's last frame);
#  * the same with time.through_wall_inertia = 9 at 8 MPa, split between two column releases (the coupled
#    columns, and the column sums of the column-translation bound, are rebuilt from the broken links);
#  * the energy the cohesive ties gave back (summary.json), booked per tie across the restart;
#  * SIGTERM during a run: exit 1, summary.json says "stopped", the checkpoint is written, and --restart
#    finishes the run with the same history as the run in one go;
#  * --restart with a changed deck key, or a finished run without a later time.end: exit 2 naming the cause
#    (and, for a changed key, the --set that continues the run as written), outputs untouched.
# With the mixed tie law (the default from session 43) the 5 MPa legs hold no tie (they are the branch law's,
# byte for byte), so a held tie's state across a restart is exercised by the 8 MPa legs.
# Usage: test_restart.sh <detfrac binary> <source dir>
set -u
bin=$1; src=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cd "$work"
export DETFRAC_NO_PICTURES=1
fail=0
case_toml="$src/cases/chao_2in.toml"
S=(--threads 1 --set 'tube.length="60 mm"' --set 'notch.z_center="30 mm"' --set 'notch.length="25.4 mm"'
   --set 'particles.spacing="2 mm"' --set 'load.source="static"' --set 'load.pressure="5 MPa"'
   --set 'load.ramp="50 us"' --set fracture.threshold_factor=1 --set 'probe=[]' --set 'output.interval="10 us"'
   --set 'load.venting="exponential"' --set 'load.venting_time="20 us"' --set 'load.venting_distance="10 mm"'
   --set fracture.threshold_scatter=0.1 --set 'output.ligament_interval="20 us"')
run() { "$bin" run "$case_toml" "${S[@]}" "$@" >log.txt 2>&1; }
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; cat log.txt; fail=1; fi; }

run --out whole --set 'time.end="70 us"'; check '[ $? -eq 0 ]' "run in one go"
cut=$(grep -o '"cut_links": [0-9]*' whole/summary.json | grep -o '[0-9]*$')
check '[ "${cut:-0}" -gt 0 ]' "the reference run cracks ($cut links cut)"

run --out split --set 'time.end="59 us"'; check '[ $? -eq 0 ] && [ -s split/checkpoint.h5 ]' "first leg to 59 us writes checkpoint.h5"
first=$(grep -o '"cut_links": [0-9]*' split/summary.json | grep -o '[0-9]*$')
check '[ "${first:-0}" -gt 0 ] && [ "$first" -lt "$cut" ]' "the split falls while the crack grows ($first of $cut links cut by 59 us)"
run --out split --set 'time.end="70 us"' --restart; check '[ $? -eq 0 ] && grep -q "restart from" log.txt' "--restart continues to 70 us"
check 'cmp -s whole/history.csv split/history.csv' "history.csv of the continued run equals the run in one go"
check 'cmp -s whole/crack_map.csv split/crack_map.csv' "crack_map.csv of the continued run equals the run in one go"
# ligament_history.csv has a row every 20 us (0, 20, 40, 60) and at the end (70), and the first leg's end (59 us)
# adds one of its own without using up the 60 us row.
check '[ -s whole/ligament_history.csv ] && ! grep -vxFf split/ligament_history.csv whole/ligament_history.csv && [ $(wc -l < split/ligament_history.csv) -eq $(( $(wc -l < whole/ligament_history.csv) + 1 )) ]' \
  "ligament_history.csv of the continued run: every row of the run in one go, and the split's own frame"
check 'grep -q "\"restarted\": true" split/summary.json' "summary.json records the restart"
# Each cohesive tie books its own work, from the q and s of its last call, which the restart rebuilds from the
# restored positions (CohesiveZones::resume_at): the energy the ties gave back comes out the same.
rj() { grep -o '"returned_J": [0-9.e+-]*' "$1/summary.json" | grep -o '[0-9.e+-]*$'; }
check '[ -n "$(rj whole)" ] && awk -v r="$(rj whole)" "BEGIN { exit !(r + 0 > 0) }" && [ "$(rj whole)" = "$(rj split)" ]' \
  "the ties' given-back energy of the continued run equals the run in one go ($(rj whole) J)"

# The same with the through-wall mass scaling (time.through_wall_inertia): which columns are still coupled, and
# the column sums the column-translation bound reads, are rebuilt on restart from the broken links, so the
# continued run must again equal the run in one go. At 8 MPa the cracks cut loose fragments whose columns are
# released (with the mixed tie law, the default from session 43: none by 70 us, 1 by 80 and 90 us, 3 by 95 us;
# the bounded law of sessions 40-42: 3 by 60 us, 4 by 70 and 80 us, 5 by 95 us; the branch law before: 2 by
# 80 us, 3 by 90 us), so the split at 80 us falls after a release and before another: the restart must
# rebuild the released set and the column sums, and release the next one itself.
W=(--set 'load.pressure="8 MPa"' --set time.through_wall_inertia=9)
run --out wall_whole --set 'time.end="95 us"' "${W[@]}"
check '[ $? -eq 0 ]' "through-wall scaling: run in one go"
# The energy ledger of the same run: mass added to a coupled column's member changes the column's relative
# kinetic energy too, which add_mass books with the column's whole kinetic energy. Booking only the lumped
# part left 2.0e-4 here (this run lumped: 3.4e-6; with the column's energy booked: 4.2e-5 with the bounded tie
# law, 4.4e-5 with the mixed).
emax=$(grep -o '"energy_error_max": [0-9.e+-]*' wall_whole/summary.json | grep -o '[0-9.e+-]*$')
check 'awk -v e="${emax:-1}" "BEGIN { exit !(e + 0 < 1e-4) }"' \
  "through-wall scaling: energy balance error max ${emax:-missing} < 1e-4 with mass added beside the cracks"
released() { grep -o '"columns_released": [0-9]*' "$1/summary.json" | grep -o '[0-9]*$'; }
run --out wall_split --set 'time.end="80 us"' "${W[@]}"
before=$(released wall_split); all=$(released wall_whole)
check '[ "${before:-0}" -gt 0 ] && [ "$before" -lt "${all:-0}" ]' \
  "through-wall scaling: columns released before the split ($before) and after it ($all by 95 us)"
run --out wall_split --set 'time.end="95 us"' "${W[@]}" --restart
check '[ $? -eq 0 ] && cmp -s wall_whole/history.csv wall_split/history.csv && cmp -s wall_whole/crack_map.csv wall_split/crack_map.csv' \
  "through-wall scaling: history.csv and crack_map.csv of the continued run equal the run in one go"
check '[ -n "$all" ] && [ "$(released wall_split)" = "$all" ]' "through-wall scaling: the continued run releases the same columns"

# The same with meshfree.through_wall_filter: which columns a broken link splits (which the filter then leaves
# alone) is rebuilt on restart from the broken links, not checkpointed, so the continued run must equal the run
# in one go. At 8 MPa fragments cut loose split 7 columns by 80 us (premise), and the split falls after them.
T=(--set 'load.pressure="8 MPa"' --set meshfree.through_wall_filter=true)
splits() { grep -o '"split_columns": [0-9]*' "$1/summary.json" | grep -o '[0-9]*$'; }
run --out twf_whole --set 'time.end="90 us"' "${T[@]}"; check '[ $? -eq 0 ]' "through-wall filter: run in one go"
run --out twf_split --set 'time.end="80 us"' "${T[@]}"
check '[ "$(splits twf_split)" -gt 0 ] 2>/dev/null' "through-wall filter: columns split before the restart ($(splits twf_split))"
run --out twf_split --set 'time.end="90 us"' "${T[@]}" --restart
check '[ $? -eq 0 ] && cmp -s twf_whole/history.csv twf_split/history.csv && cmp -s twf_whole/crack_map.csv twf_split/crack_map.csv' \
  "through-wall filter: history.csv and crack_map.csv of the continued run equal the run in one go"

# A stop by SIGTERM once the run is well under way, then a restart.
"$bin" run "$case_toml" "${S[@]}" --out stop --set 'time.end="70 us"' >log.txt 2>&1 &
pid=$!
for _ in $(seq 1 600); do  # the run logs its progress every ~30 s; wait for the first snapshots instead
  [ -e stop/particles_00003.vtu ] && break
  sleep 0.05
done
kill -TERM $pid; wait $pid; rc=$?
check '[ $rc -eq 1 ] && grep -q "\"stopped\"" stop/summary.json && [ -s stop/checkpoint.h5 ]' \
  "SIGTERM: exit 1 (got $rc), summary.json says stopped, checkpoint written"
run --out stop --set 'time.end="70 us"' --restart; check '[ $? -eq 0 ]' "--restart after the stop"
check 'cmp -s whole/history.csv stop/history.csv' "history.csv after stop + restart equals the run in one go"

# Refusals: exit 2, nothing touched.
cp stop/summary.json before.json
run --out stop --set 'time.end="70 us"' --set fracture.threshold_factor=2 --restart; rc=$?
check '[ $rc -eq 2 ] && grep -q "deck differs" log.txt && grep -q "threshold_factor: was 1, now 2" log.txt && cmp -s before.json stop/summary.json' "a changed deck is refused (exit $rc)"
check 'grep -qF -- "add --set fracture.threshold_factor='"'"'1'"'"'" log.txt' "the refusal names the --set that continues the run as written"
run --out stop --set 'time.end="70 us"' --restart; rc=$?
check '[ $rc -eq 2 ] && grep -q "raise" log.txt && cmp -s before.json stop/summary.json' "a finished run without a later time.end is refused (exit $rc)"
run --out nothing_here --restart; rc=$?
check '[ $rc -eq 2 ] && [ ! -e nothing_here ]' "--restart without a checkpoint is refused (exit $rc)"
exit $fail
