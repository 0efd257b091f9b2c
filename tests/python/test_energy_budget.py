#!/usr/bin/python3
"""The figures of scripts/validation/energy_budget.py against a hand-made run folder whose answers are known:
a history.csv with a linear load and one burst of falling tie work (three steps of −2, −5 and −3 J while the
kinetic energy rises by 9.5 J) among small falls that must not count, a gas_vent.csv and a
ligament_history.csv. The budget at a time between rows must take the first row at or after it; the burst
must come back with its start, its length, its fall and the kinetic energy's rise, exactly; a threshold above
its fall must find none.
Usage: test_energy_budget.py"""
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "validation"))
import energy_budget  # noqa: E402

HEAD = ("time_s,kinetic_J,strain_energy_J,internal_work_J,stress_work_J,external_work_J,damping_work_J,"
        "fracture_J,cohesive_J,mass_scaling_J,broken_links,added_mass_kg,energy_error")


def write_run(d):
    rows = []
    coh = 0.0
    falls = {40: -2.0, 41: -5.0, 42: -3.0, 10: -0.004, 70: -0.004}  # J per step; the small ones are noise
    for n in range(100):
        t = n * 1e-5  # s: 0 .. 0.99 ms
        coh += falls.get(n, 0.01)
        ke = 0.5 * n + (9.5 if n >= 42 else 0.0)
        rows.append(f"{t},{ke},{0.01 * n},{0},{0.2 * n},{n},{0},{0},{coh},{0},{10 * n},{1e-6 * n},{1e-5}")
    (d / "history.csv").write_text(HEAD + "\n" + "\n".join(rows) + "\n")
    vent = ["time_s,open_area_m2,vented_mass_kg,gas_mass_kg"] + [
        f"{n * 1e-5},{1e-6 * n},{1e-5 * n},{0.01 - 1e-5 * n}" for n in range(100)]
    (d / "gas_vent.csv").write_text("\n".join(vent) + "\n")
    (d / "ligament_history.csv").write_text("time_s,ligament_upstream,ligament_downstream\n0,288,288\n"
                                            "0.0005,200,150\n0.001,100,90\n")


def main():
    fails = []

    def check(what, got, want, tol=1e-12):
        if isinstance(want, str):
            ok = got == want
        else:
            ok = abs(got - want) <= tol * max(1.0, abs(want))
        if not ok:
            fails.append(f"{what}: got {got}, want {want}")

    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        write_run(d)
        b = energy_budget.budget(d, [0.255, 5.0])
        check("times reached (5 ms is past the end)", len(b), 1)
        r = b[0]
        # 0.255 ms lies between rows 25 and 26: the row at or after it is n = 26.
        check("W_ext at 0.255 ms", r["external_work_J"], 26.0)
        check("KE", r["kinetic_J"], 13.0)
        check("links", r["broken_links"], 260.0)
        check("open area (cm²)", r["open_area_cm2"], 26e-6 * 1e4)
        check("vented share (%)", r["vented_pct"], 100 * 26e-5 / 0.01)
        check("ligament at 0.255 ms (the row at or after it)", r["ligament"], "200 / 150")
        found = energy_budget.bursts(d, 0.5)
        check("bursts found", len(found), 1)
        if found:
            t, n, fall, dke, links = found[0]
            check("burst start (the row before the first fall)", t, 39e-5)
            check("burst steps", n, 3)
            check("fall of W_coh", fall, -10.0, 1e-9)
            check("rise of KE over it", dke, 0.5 * 3 + 9.5, 1e-9)
            check("links over it", links, 30.0)
        check("a threshold above the fall finds none", len(energy_budget.bursts(d, 10.5)), 0)
    if fails:
        print("FAIL:\n  " + "\n  ".join(fails))
        sys.exit(1)
    print("energy_budget: budget rows and tie-work bursts as built")


if __name__ == "__main__":
    main()
