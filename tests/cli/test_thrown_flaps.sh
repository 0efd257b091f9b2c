#!/usr/bin/env bash
# test_thrown_flaps.sh — the thrown-flap figures of summary.json (fracture.max_outward_displacement_m,
# fracture.particles_beyond_inner_radius; run/pipeline.cpp outward_motion) and the warning that the rigid-tube
# load over-drives them (docs/validation.md, "What shreds the flaps late"):
#  * a short notched Al tube (inner radius 5 mm, 30 mm long, an 8 mm notch) under a static 20 MPa, threshold
#    σ0, no venting: the notch opens and its flaps, pressed by p/(ρ h) ≈ 8e6 m/s², fly out farther than the
#    radius within 60 µs. The summary's figures must equal those computed independently from the last
#    snapshot's positions and displacements (scripts/plots/detfrac_vtu.py and flap_motion.py; float32 fields,
#    so within 1 µm), and the log must warn. The tube (the default elastic material) ends in fragments, so the
#    run also checks the energy bookkeeping of erosion and cutting loose: the balance KE + U + released +
#    mass-scaling work = W_ext closes to the leapfrog's error (max relative 1e-2; it was 14.5 when a fragment
#    eroded after it had been screened booked a ψ it never stored), and the stored plus released energy equals
#    the work the stresses did, U + released = Σ V ∫ P : dF (an identity for a hyperelastic material, up to
#    the trapezoid's error: within 0.1 %);
#  * ligament_history.csv of that run against exact properties (never rising; from the intact value; 0 from
#    the frame the union-find check found the side severed; its last row the summary's);
#  * the same run stopped at 20 µs, before any flap has gone that far: no particle beyond, no warning;
#  * the same to 60 µs with load.venting = "exponential": the figures are reported, and no warning (the load
#    is relieved; that the relief is right is the venting tests' business);
#  * the same with load.flap_release_distance = 5 mm: no warning, and less load work than the rigid run's
#    (the release's own figures are checked against a closed form in Load.FlapRelease*).
# Usage: test_thrown_flaps.sh <detfrac binary> <source dir>
set -u
bin=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cd "$work"
export DETFRAC_NO_PICTURES=1
fail=0
printf '[case]\nname = "flap"\n' > flap.toml
S=(--threads 1 --set 'tube.inner_radius="5 mm"' --set 'tube.length="30 mm"' --set 'notch.z_center="15 mm"'
   --set 'notch.length="8 mm"' --set 'particles.spacing="1 mm"' --set 'load.source="static"'
   --set 'load.pressure="20 MPa"' --set fracture.enabled=true --set fracture.threshold_factor=1
   --set 'output.interval="10 us"' --set 'output.ligament_interval="0 s"' --set 'probe=[]')
run() { "$bin" run flap.toml "${S[@]}" "$@" >log.txt 2>&1; }
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; cat log.txt; fail=1; fi; }
# field SUMMARY KEY [SECTION]: summary.json's SECTION.KEY (SECTION fracture unless given)
field() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[3]][sys.argv[2]])" "$1" "$2" "${3:-fracture}"; }
# The figures from the last snapshot, independently of the C++ (flap_motion.py's snapshot_figures on the VTU
# reader): max outward motion (m) and the count beyond R_i = 5 mm.
from_vtu() {
  /usr/bin/python3 - "$1" "$src" <<'EOF'
import sys
from pathlib import Path
sys.path.insert(0, str(Path(sys.argv[2]) / "scripts" / "plots"))
sys.path.insert(0, str(Path(sys.argv[2]) / "scripts" / "validation"))
from detfrac_vtu import read_pvd, read_vtu
from flap_motion import snapshot_figures
v = read_vtu(read_pvd(Path(sys.argv[1]) / "particles.pvd")[-1][1])
fig = snapshot_figures(v, 0.0, 1.0, 5e-3)
print(f"{fig['max_outward_m']:.9g} {round(fig['moved_fraction'] * v['n'])}")
EOF
}
near() { /usr/bin/python3 -c "import sys; sys.exit(not abs(float(sys.argv[1]) - float(sys.argv[2])) <= float(sys.argv[3]))" "$@"; }

run --out thrown --set 'time.end="60 us"'; check '[ $? -eq 0 ]' "rigid load to 60 us"
read -r vmax vcount <<<"$(from_vtu thrown)"
smax=$(field thrown/summary.json max_outward_displacement_m)
scount=$(field thrown/summary.json particles_beyond_inner_radius)
check "[ '$scount' -gt 0 ] 2>/dev/null" "flaps thrown beyond the 5 mm radius ($scount particles, up to $smax m)"
check "near '$smax' '$vmax' 1e-6" "max outward motion $smax m equals the snapshot's $vmax m"
# a particle within float32 rounding of the radius may fall either side
check "near '$scount' '$vcount' 1" "particles beyond the radius: summary $scount, snapshot $vcount"
check 'grep -q "moved outward farther than the tube.s inner radius" log.txt' "the log warns that the rigid load over-drives the flaps"
emax=$(field thrown/summary.json energy_error_max solid)
check "near '$emax' 0 1e-2" "energy balance of the fragmenting tube closes (max relative error $emax)"
read -r stored work <<<"$(/usr/bin/python3 - thrown "$(field thrown/summary.json released_stored_energy_J)" <<'EOF'
import csv, sys
from pathlib import Path
d = Path(sys.argv[1])
last = list(csv.DictReader(open(d / "history.csv")))[-1]
print(float(last["strain_energy_J"]) + float(sys.argv[2]), last["stress_work_J"])
EOF
)"
check "near '$stored' '$work' $(/usr/bin/python3 -c "print(1e-3 * abs(float('$work')))")" \
  "stored + released energy $stored J equals the stress work $work J"

# ligament_history.csv (the ligament of each side at every frame) against exact properties: links only ever
# break, so each side's count never rises; it starts at the uncracked tube's (ligament_intact_*); by Menger's
# theorem it is 0 exactly from the frame at which the independent union-find check (SeveranceTimes) first
# found that side severed, and never 0 on a side not severed; its last row is the summary's.
lig=$(/usr/bin/python3 - thrown/ligament_history.csv thrown/summary.json <<'EOF'
import csv, json, sys
rows = [(float(r["time_s"]), int(float(r["ligament_upstream"])), int(float(r["ligament_downstream"])))
        for r in csv.DictReader(open(sys.argv[1]))]
fr = json.load(open(sys.argv[2]))["fracture"]
bad = []
for k, side in ((1, "upstream"), (2, "downstream")):
    col = [r[k] for r in rows]
    if any(b > a for a, b in zip(col, col[1:])):
        bad.append(f"{side} rises: {col}")
    if col[0] != fr[f"ligament_intact_particles_{side}"]:
        bad.append(f"{side} starts at {col[0]}, intact {fr[f'ligament_intact_particles_{side}']}")
    if col[-1] != fr[f"ligament_particles_{side}"]:
        bad.append(f"{side} ends at {col[-1]}, summary {fr[f'ligament_particles_{side}']}")
    zero = next((r[0] for r in rows if r[k] == 0), None)
    t_sev = fr[f"severed_{side}_time_s"]  # the CSV's times carry 10 digits
    if (zero is None) != (t_sev is None) or (zero is not None and abs(zero - t_sev) > 1e-9 * t_sev):
        bad.append(f"{side} first 0 at {zero}, severed at {fr[f'severed_{side}_time_s']}")
print("; ".join(bad) if bad else
      f"ok {len(rows)} frames, upstream {[r[1] for r in rows]}, downstream {[r[2] for r in rows]}")
EOF
)
check '[ "${lig%% *}" = ok ]' "ligament_history.csv: never rising, from the intact value to the summary's, 0 from the severance frame on ($lig)"
# the log reports each row once links have broken: its last line gives the last row's figures
last_row=$(tail -n 1 thrown/ligament_history.csv | awk -F, '{printf "upstream %s, downstream %s", ($2 == 0 ? "0 (severed)" : $2), ($3 == 0 ? "0 (severed)" : $3)}')
last_log=$(grep -o 'ligament at t = .*particles' log.txt | tail -n 1)
check '[ -n "$last_log" ] && [ "${last_log#*s: }" = "$last_row particles" ]' "the log's last ligament line ($last_log) is the last row ($last_row)"

run --out early --set 'time.end="20 us"'; check '[ $? -eq 0 ]' "rigid load to 20 us"
check "[ \"\$(field early/summary.json particles_beyond_inner_radius)\" = 0 ]" "nothing beyond the radius by 20 us"
check '! grep -q "moved outward farther" log.txt' "no warning by 20 us"

run --out vented --set 'time.end="60 us"' --set 'load.venting="exponential"' --set 'load.venting_time="2 us"'
check '[ $? -eq 0 ]' "vented load to 60 us"
check "near \"\$(field vented/summary.json max_outward_displacement_m)\" \"\$(from_vtu vented | cut -d' ' -f1)\" 1e-6" \
  "vented run: the figure is reported ($(field vented/summary.json max_outward_displacement_m) m)"
check '! grep -q "moved outward farther" log.txt' "vented run: no warning"

# The rigid load letting go of wall thrown out of the bore: no warning, and less work done on the tube than
# by the load that follows the flaps out (the same path to the first 2.5 mm of outward motion, none beyond 5).
run --out released --set 'time.end="60 us"' --set 'load.flap_release_distance="5 mm"'
check '[ $? -eq 0 ]' "released load to 60 us"
check '! grep -q "moved outward farther" log.txt' "released load: no warning"
last_work() { /usr/bin/python3 -c "import csv,sys; print(list(csv.DictReader(open(sys.argv[1])))[-1]['external_work_J'])" "$1/history.csv"; }
w_rigid=$(last_work thrown); w_released=$(last_work released)
check "/usr/bin/python3 -c 'import sys; sys.exit(not 0 < $w_released < $w_rigid)'" \
  "the released load does less work ($w_released J) than the one that follows the flaps ($w_rigid J)"
exit $fail
