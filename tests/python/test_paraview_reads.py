#!/usr/bin/python3
"""ParaView itself opens detfrac's .pvd/.vtu series (DESIGN.md: ParaView 5.11 must open the output).
Skipped (exit 77) where Debian's python3-paraview is not installed; CI does not install it (it is large).
Usage: test_paraview_reads.py <detfrac binary> <source dir>"""
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    from paraview.simple import PVDReader
except ImportError:
    print("python3-paraview not installed: skipped")
    sys.exit(77)


def main():
    binary, src = sys.argv[1], Path(sys.argv[2])
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "o"
        cmd = [binary, "run", str(src / "cases/chao_1in.toml"), "--out", str(out), "--set", "tube.length=0.06",
               "--set", "notch.z_center=0.03", "--set", "probe=[]", "--set", 'time.end="3 us"', "--set", 'output.interval="1 us"',
               "--set", 'output.fields=["displacement", "velocity", "stress", "effective_stress"]']
        subprocess.run(cmd, check=True, capture_output=True)
        r = PVDReader(FileName=str(out / "particles.pvd"))
        times = list(r.TimestepValues)
        r.UpdatePipeline(times[-1])
        info = r.GetDataInformation()
        arrays = sorted(r.PointData.keys())
        n = int(subprocess.run(["grep", '"nodes"', str(out / "summary.json")], capture_output=True, text=True).stdout.split(":")[1].strip(" ,\n"))
    assert len(times) >= 3, times
    assert info.GetNumberOfPoints() == n, (info.GetNumberOfPoints(), n)
    assert arrays == ["displacement", "effective_stress", "stress", "velocity"], arrays
    print(f"ParaView read {len(times)} snapshots of {n} points with {arrays}")


if __name__ == "__main__":
    main()
