#!/usr/bin/env bash
# test_cli.sh — the command-line contract of DESIGN.md: exit codes 0/1/2, `check` writes nothing,
# an invalid deck creates no output folder and leaves an existing one untouched, `run` writes every
# file the contract lists.  Usage: test_cli.sh <detfrac binary> <source dir>
set -u
bin=$1; src=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cd "$work"
fail=0
expect() {  # expect <code> <needle or -> <args...>
  local code=$1 needle=$2; shift 2
  "$bin" "$@" >out.txt 2>err.txt; local rc=$?
  if [ "$rc" -ne "$code" ]; then echo "FAIL: detfrac $* -> exit $rc, expected $code"; cat err.txt; fail=1; return; fi
  if [ "$needle" != "-" ] && ! grep -qF -- "$needle" out.txt err.txt; then
    echo "FAIL: detfrac $* -> message lacks '$needle'"; cat err.txt; fail=1; return; fi
  echo "ok: exit $rc: detfrac $*"
}
small=(--set 'tube.length="60 mm"' --set 'notch.z_center="30 mm"' --set 'notch.length="25.4 mm"' --set 'particles.spacing="2 mm"' --set 'time.end="2 us"')

expect 0 "detfrac" --version
expect 2 - --no-such-option
expect 2 "cannot read case deck" check no_such_file.toml
expect 0 "nodes" check "$src/cases/chao_2in.toml"
[ -z "$(ls -A | grep -v -e out.txt -e err.txt)" ] || { echo "FAIL: check wrote files: $(ls)"; fail=1; }

cat > typo.toml <<'T'
[tube]
inner_radus = "19.75 mm"
T
expect 2 "typo.toml:2: tube.inner_radus: unknown key; did you mean 'tube.inner_radius'" run typo.toml --out fresh
[ ! -e fresh ] || { echo "FAIL: an invalid deck created its output folder"; fail=1; }

mkdir keep && echo "precious" > keep/summary.json
expect 2 "notch.depth" run "$src/cases/chao_2in.toml" --out keep --set 'notch.depth="1 mm"'
expect 2 "particles.layers" run "$src/cases/chao_2in.toml" --out keep --set particles.layers=1
expect 2 "load.source" run "$src/cases/chao_2in.toml" --out keep --set load.source=bogus
expect 2 "allowed" run "$src/cases/chao_2in.toml" --out keep --set 'tube.length="-1 m"'
expect 2 "meshfree.through_wall_filter" run "$src/cases/chao_2in.toml" --out keep --set meshfree.through_wall_filter=true --set 'material.model="elastic"'
expect 2 "particles.layers = 3" run "$src/cases/chao_2in.toml" --out keep --set meshfree.through_wall_filter=true --set particles.layers=4
expect 2 "particles.jitter = 0" run "$src/cases/chao_2in.toml" --out keep --set meshfree.through_wall_filter=true --set particles.jitter=0.1
# A partial deck (--with): a missing, malformed or mistyped one is refused like the deck itself.
expect 2 "cannot read partial deck (--with) 'no_such.toml'" run "$src/cases/chao_2in.toml" --out keep --with no_such.toml
printf '[time]\nsafty = 0.7\n' > typo_with.toml
expect 2 "typo_with.toml:2: time.safty: unknown key; did you mean 'time.safety'" run "$src/cases/chao_2in.toml" --out keep --with typo_with.toml
[ "$(cat keep/summary.json)" = "precious" ] && [ "$(ls keep)" = "summary.json" ] || { echo "FAIL: an invalid deck touched existing output"; fail=1; }
rm -f typo_with.toml

# The shipped partial deck of the long runs resolves to exactly the deck of the --set command that
# docs/validation.md ("Session 28") gives for them, with the through-wall inertia of "Session 30".
resolved_body() { sed -n '/^# Run it again/,/^\[provenance\]/p' out.txt; }
expect 0 "nodes" check "$src/cases/chao_1in.toml" --with "$src/cases/partial/release_set_140k.toml"
resolved_body > with.txt
expect 0 "nodes" check "$src/cases/chao_1in.toml" --set particles.spacing='"1.58 mm"' --set load.venting='"coupled"' \
  --set gas.solver='"finite_volume"' --set load.discharge_coefficient=0.3 --set tube.ends='"pinned"' \
  --set fracture.energy='"24 kJ/m^2"' --set gas.initial_pressure='"150 kPa"' --set load.flap_release_distance='"40 mm"' \
  --set time.end='"3.0 ms"' --set time.through_wall_inertia=3
resolved_body > set.txt
if [ ! -s with.txt ] || ! cmp -s with.txt set.txt; then
  echo "FAIL: cases/partial/release_set_140k.toml does not resolve like the documented --set command"; diff with.txt set.txt | head; fail=1
fi
rm -f with.txt set.txt
# --with repeats, on either side of the case; the later file wins (and keeps this check at 34.6k particles).
printf '[time]\nsafety = 0.5\n[particles]\nspacing = "3.16 mm"\n' > later.toml
expect 0 "overlays = [ \"$src/cases/partial/release_set_140k.toml\", \"later.toml\" ]" \
  check --with "$src/cases/partial/release_set_140k.toml" "$src/cases/chao_1in.toml" --with later.toml
grep -qx 'safety = 0.5' out.txt && grep -q '^spacing = "3.16 mm"' out.txt && grep -q '^ends = "pinned"' out.txt ||
  { echo "FAIL: two --with files did not both reach the resolved deck, the later one winning"; fail=1; }
rm -f later.toml

expect 0 "results in" run "$src/cases/chao_2in.toml" --out res --threads 1 "${small[@]}" \
  --set 'probe=[{name="h", z="30 mm", theta="90 deg", quantity="hoop_strain"}]'
for f in resolved.toml summary.json history.csv probes.csv particles.pvd particles_00000.vtu; do
  [ -s "res/$f" ] || { echo "FAIL: run did not write $f"; fail=1; }
done
head -1 res/probes.csv | grep -qx "time_s,h" || { echo "FAIL: probes.csv header: $(head -1 res/probes.csv)"; fail=1; }
for k in version case nodes links steps dt_s t_end_s wall_s threads node_steps_per_s; do
  grep -q "\"$k\"" res/summary.json || { echo "FAIL: summary.json lacks $k"; fail=1; }
done
ls -a res | grep -q '\.tmp' && { echo "FAIL: temporary files left in res/"; fail=1; }
# A numerical blow-up: exit 3, the message says where and when, and the last good state is written. The
# wall is launched outward at 7 km/s, above the dilatational wave speed (6.1 km/s) that bounds any material
# speed, which the solver's state check must report as a blow-up.
expect 3 "blow-up at particle" run "$src/cases/chao_2in.toml" --out blow --threads 1 "${small[@]}" \
  --set 'material.model="elastic"' --set fracture.enabled=false --set 'load.source="none"' \
  --set 'initial.radial_velocity="7000 m/s"' --set 'time.end="10 us"' --set 'probe=[]'
grep -qF "last good state" err.txt || { echo "FAIL: the blow-up message lacks the last good state"; fail=1; }
[ -s blow/particles.pvd ] && [ -s blow/summary.json ] || { echo "FAIL: a blow-up left no last good state"; fail=1; }
# The energy balance as a blow-up check (time.max_energy_error): an instability that flings particles slower
# than the wave speed shows only there. A healthy run's error (~1e-4 here) against a bound of 1e-9: exit 3
# once the first 100 steps have passed, naming the error and the key, the last good state written.
expect 3 "energy balance error" run "$src/cases/chao_2in.toml" --out blow_energy --threads 1 "${small[@]}" \
  --set 'time.end="4 us"' --set time.max_energy_error=1e-9 --set 'probe=[]'
grep -qF "time.max_energy_error" err.txt && grep -qF "last good state" err.txt ||
  { echo "FAIL: the energy blow-up message lacks the key or the last good state"; fail=1; }
[ -s blow_energy/particles.pvd ] && [ -s blow_energy/summary.json ] || { echo "FAIL: an energy blow-up left no last good state"; fail=1; }
# Gas: a gas-only case checks and runs (coarse and short here), an uncalibrated fill is refused with exit 2.
expect 0 "model CJ state" check "$src/cases/detonation_100kPa.toml"
expect 2 "gas.cfl" check "$src/cases/detonation_100kPa.toml" --set gas.cfl=0.4
expect 2 "gas.initial_pressure" check "$src/cases/detonation_100kPa.toml" --set 'gas.initial_pressure="50 kPa"'
expect 0 "results in" run "$src/cases/detonation_100kPa.toml" --out gasres --set 'gas.resolution="5 mm"' \
  --set 'gas.end_time="1.2 ms"'
for f in resolved.toml summary.json gas_pressure.csv gas_history.csv gas_front.csv gas_xt.csv gas_profile.csv; do
  [ -s "gasres/$f" ] || { echo "FAIL: gas run did not write $f"; fail=1; }
done
for k in cj_speed_m_s cj_pressure_Pa front_speed_m_s peak_pressure_Pa plateau_pressure_Pa plateau_end_speed_m_s; do
  grep -q "\"$k\"" gasres/summary.json || { echo "FAIL: summary.json gas object lacks $k"; fail=1; }
done
# resolved.toml runs again as it is and gives the same particle count.
expect 0 "results in" run res/resolved.toml --out res2
n1=$(grep '"nodes"' res/summary.json); n2=$(grep '"nodes"' res2/summary.json)
[ "$n1" = "$n2" ] || { echo "FAIL: resolved.toml re-run differs: $n1 vs $n2"; fail=1; }
exit $fail
