#!/usr/bin/env bash
# test_coupled.sh — the two-way gas load (load.venting = "coupled", gas/coupled.hpp) on a small notched tube
# cracked by a short detonation run (driver 0.1 m, 60 mm specimen, threshold 0.7 σ0 so it cracks within
# 80 µs), with the finite-volume gas (the one coupled venting allows). Checked against the rigid-tube run the
# same output holds (gas_pressure.csv, the gas stage's table):
#  * with fracture off nothing opens and the live gas is the rigid-tube run: the notch probe's pressure equals
#    the table's to 1 % over 15-40 µs, after the front (12.5 µs) has passed (they differ only in where each
#    samples the same solution in time, and in the gas step cut to land on the arrival);
#  * once open, gas leaves: vented mass > 0, and at 80 µs the notch pressure is below the rigid run's;
#  * gas_live_pressure.csv (the live load along the specimen every 2 µs) covers the specimen, has a row every
#    2 µs and, with nothing open, equals the rigid run at the notch to 1 %;
#  * restart identity: a run to 60 µs continued with --restart to 80 µs gives history.csv, probes.csv,
#    gas_vent.csv and gas_live_pressure.csv equal, bit for bit, to the run in one go (the gas state is in the
#    checkpoint).
# The gas starts from the hot region (gas.ignition = "hot_region", the default before session 26), as when the 1 %
# was set: 0.1 m from the closed end the similarity start's Taylor-Zel'dovich fan right behind the front is
# steeper, and the two samplings differ by up to 1.10 % at 15.0 µs (2.5 µs after the front), against 0.68 %.
# Usage: test_coupled.sh <detfrac binary> <source dir>
set -u
bin=$1; src=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cd "$work"
export DETFRAC_NO_PICTURES=1
fail=0
S=(--threads 1 --set 'tube.length="60 mm"' --set 'notch.z_center="30 mm"' --set 'notch.length="25.4 mm"'
   --set 'particles.spacing="2 mm"' --set 'load.source="gas"' --set 'gas.driver_length="0.1 m"'
   --set fracture.threshold_factor=0.7 --set 'output.interval="10 us"' --set 'load.venting="coupled"'
   --set 'gas.solver="finite_volume"' --set 'gas.ignition="hot_region"'
   --set 'probe=[{name = "p_notch", z = "30 mm", theta = "180 deg", quantity = "pressure"}]')
run() { "$bin" run "$src/cases/chao_2in.toml" "${S[@]}" "$@" >log.txt 2>&1; }
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; tail -n 20 log.txt; fail=1; fi; }

run --out intact --set 'time.end="40 us"' --set fracture.enabled=false; check '[ $? -eq 0 ]' "coupled run, fracture off"
run --out whole --set 'time.end="80 us"'; check '[ $? -eq 0 ]' "coupled run in one go"
/usr/bin/python3 - whole intact <<'PY' || fail=1
import csv, json, sys
d, intact = sys.argv[1], sys.argv[2]
s = json.load(open(f"{d}/summary.json"))
vent = list(csv.DictReader(open(f"{d}/gas_vent.csv")))
probe = list(csv.DictReader(open(f"{d}/probes.csv")))
rows = list(csv.reader(open(f"{d}/gas_pressure.csv")))
ts = [float(t) for t in rows[0][1:]]
table = {float(r[0]): [float(v) for v in r[1:]] for r in rows[1:]}
z = min(table, key=lambda zz: abs(zz - 0.030))
def rigid(t):  # the table's p(z = 30 mm, t), linear in t
    j = max(k for k in range(len(ts) - 1) if ts[k] <= t)
    f = (t - ts[j]) / (ts[j + 1] - ts[j])
    return (1 - f) * table[z][j] + f * table[z][j + 1]
t_open = next((float(r["time_s"]) for r in vent if float(r["open_area_m2"]) > 0), None)
ok = True
def say(cond, text):
    global ok
    print(("ok: " if cond else "FAIL: ") + text)
    ok &= cond
say(t_open is not None and t_open > 20e-6, f"the wall opens after the front has passed the notch (t = {t_open})")
closed = list(csv.DictReader(open(f"{intact}/probes.csv")))
worst = max(abs(float(r["p_notch"]) - rigid(float(r["time_s"]))) / rigid(float(r["time_s"]))
            for r in closed if 15e-6 <= float(r["time_s"]))
say(worst < 0.01, f"with nothing open the coupled load is the rigid run's (largest difference {100 * worst:.3f} %)")
say(json.load(open(f"{intact}/summary.json"))["venting"]["vented_mass_kg"] == 0, "and nothing vents")
# gas_live_pressure.csv: the live load along the specimen every 2 us; with nothing open, the rigid run's too.
live = list(csv.reader(open(f"{intact}/gas_live_pressure.csv")))
zs = [float(v) for v in live[0][1:]]
k = min(range(len(zs)), key=lambda j: abs(zs[j] - z))
rows_live = [(float(r[0]), float(r[k + 1])) for r in live[1:]]
steps = [b[0] - a[0] for a, b in zip(rows_live, rows_live[1:])]
dt = json.load(open(f"{intact}/summary.json"))["dt_s"]  # a row is the first solid step at or after its mark
zt = sorted(table)
def rigid_at(zq, t):  # the table linear in z between its stations, each linear in t
    i = max(j for j in range(len(zt) - 1) if zt[j] <= zq)
    f = (zq - zt[i]) / (zt[i + 1] - zt[i])
    def at(zz):
        j = max(q for q in range(len(ts) - 1) if ts[q] <= t)
        g = (t - ts[j]) / (ts[j + 1] - ts[j])
        return (1 - g) * table[zz][j] + g * table[zz][j + 1]
    return (1 - f) * at(zt[i]) + f * at(zt[i + 1])
say(abs(zs[0] - 0.5 * (zs[1] - zs[0])) < 1e-9 and abs(zs[-1] + 0.5 * (zs[1] - zs[0]) - 0.060) < 1e-6,
    f"the live table's stations cover the 60 mm specimen ({len(zs)} bins)")
say(len(rows_live) > 10 and max(abs(d - 2e-6) for d in steps) <= dt * 1.001,
    f"a row every 2 us, to a solid step ({len(rows_live)} rows, {1e6 * min(steps):.3f}-{1e6 * max(steps):.3f} us)")
worst_live = max(abs(p - rigid_at(zs[k], t)) / rigid_at(zs[k], t) for t, p in rows_live if 15e-6 <= t)
say(worst_live < 0.01, f"and with nothing open it is the rigid run at z = {1e3 * zs[k]:.1f} mm "
    f"(largest difference {100 * worst_live:.3f} %)")
m = s["venting"]["vented_mass_kg"]
say(m > 0, f"gas vents through the cracks ({1e6 * m:.3f} mg by 80 us)")
last = probe[-1]
p_end, p_rigid = float(last["p_notch"]), rigid(float(last["time_s"]))
say(p_end < p_rigid, f"the notch pressure at 80 us is below the rigid run's ({p_end:.5g} < {p_rigid:.5g} Pa)")
sys.exit(0 if ok else 1)
PY

run --out split --set 'time.end="60 us"'; check '[ $? -eq 0 ]' "first leg to 60 us"
run --out split --set 'time.end="80 us"' --restart; check '[ $? -eq 0 ] && grep -q "restart from" log.txt' "--restart to 80 us"
for f in history.csv probes.csv gas_vent.csv gas_live_pressure.csv; do
  check "cmp -s whole/$f split/$f" "$f of the continued run equals the run in one go"
done
exit $fail
