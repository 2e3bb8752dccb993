"""Issue 6: the example scripts for the other uses (exploring one parameter,
a sweep with its diagrams, exact against regularised friction, the limiting
case of the construction) run as written, write every file they name, and
print the numbers they are there to show."""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "cli"))
from sslib import EXE, SRC, check, done  # noqa: E402

EX = os.path.join(SRC, "share", "examples")


def run_example(name):
    work = tempfile.mkdtemp()
    path = os.path.join(EX, name + ".ss")
    p = subprocess.run([EXE, path], cwd=work, capture_output=True, timeout=600,
                       env=dict(os.environ, XDG_STATE_HOME=work))
    out = p.stdout.decode()
    check(p.returncode == 0, f"{name}: exit {p.returncode}: {p.stderr.decode()[-1500:]}")
    for target in re.findall(r"\bto (\S+\.(?:png|svg|pdf|csv|json))", open(path).read()):
        f = os.path.join(work, target)
        check(os.path.exists(f) and os.path.getsize(f) > 100, f"{name}: wrote {target}")
    return out


def periods(out):
    return [float(x) for x in re.findall(r"^\s*period\s+([0-9.]+) s", out, re.M)]


out = run_example("explore_Km")
m = re.search(r"Stability boundary: Km = (-?[0-9.]+) Nms/rad", out)
check(m is not None and -11300 < float(m.group(1)) < -11150,
      f"explore_Km: the boundary in Km at M0 = 15300 Nm (about -11227): {m and m.group(1)}")
# the verdict column of the equilibria tables (whole words, not substrings:
# "stable" is part of "unstable", and the headers carry neither)
verdicts = re.findall(r"^\s+\d+\s+(?:forward|backward|stuck)\s.*\s(stable|unstable)$", out, re.M)
check("stable" in verdicts and "unstable" in verdicts,
      f"explore_Km: both stable and unstable steady states appear: {verdicts}")

out = run_example("sweep_map")
m = re.search(r"Stability boundary: M0 = ([0-9.]+) Nm", out)
check(m is not None and abs(float(m.group(1)) - 15138.61) < 0.05, "sweep_map: the boundary in M0")
rows = re.findall(r"Stability boundary at Km = (-?[\d.]+) Nms/rad: M0 = (\d+) Nm", out)
check(len(rows) >= 8, f"sweep_map: the map's boundary per row of Km: {len(rows)}")
pairs = sorted((float(k), int(m0)) for k, m0 in rows)
check(all(pairs[i][1] >= pairs[i + 1][1] for i in range(len(pairs) - 1)),
      f"sweep_map: a steeper motor line (more negative Km) keeps the drive stable to a larger M0: {pairs}")

out = run_example("exact_vs_regularised")
T = periods(out)
check(len(T) == 3, f"exact_vs_regularised: three limit cycles: {T}")
if len(T) == 3:
    check(abs(T[2] - T[0]) < abs(T[1] - T[0]), f"regularised cycle nears the exact one as eps shrinks: {T}")
    check(abs(T[2] - T[0]) < 1e-4, f"eps = 1e-5 gives the exact period within 1e-4 s: {T}")

out = run_example("limiting")
check("set M0 = 15275.7 Nm and Km = -11077.8" in out, "limiting: the exact motor line RM is set")
check("M0 = 15275.1" in out or "15275.07" in out, "limiting: the paper-rounded line is set")
done("examples")
