"""fit law through the program: the shipped synthetic characteristic
(share/examples/adhesion-measured.csv, the paper's law with a = 1.05,
c = 5.2, alpha = 0.23, beta = 0.79 and noise 0.004) is fitted back to those
values within three standard errors; apply sets them and nothing else
changes without it; the warnings for what the data cannot determine; bad
files and options fail with FILE:LINE: or the word, and a non-zero exit."""
import os
import re
import tempfile

from sslib import SRC, check, done, eq, ev

CSV = os.path.join(SRC, "share", "examples", "adhesion-measured.csv")
TRUTH = {"tau0": 0.1, "a": 1.05, "c": 5.2, "alpha": 0.23, "beta": 0.79}

rc, out, err = ev(f"fit law paper to {CSV} sigma sigma")
eq((rc, err), (0, ""), "fit runs")
rows = {m.group(1): (float(m.group(2)), float(m.group(3)), float(m.group(4)))
        for m in re.finditer(r"^  (\w+)\s+(\S+)\s+(\S+)\s+(\S+)", out, re.M)
        if m.group(1) in TRUTH}
eq(sorted(rows), sorted(TRUTH), f"the five free parameters:\n{out}")
for name, (start, fitted, se) in rows.items():
    check(abs(fitted - TRUTH[name]) <= 3 * se, f"{name}: {fitted} +- {se}, truth {TRUTH[name]}")
check("held: b = 1e-05 m/s, delta = 1e-07 m/s" in out, "held parameters named")
m = re.search(r"sqrt\(chi\^2/dof\) = (\S+) \((\d+) dof\)", out)
check(m and 0.6 < float(m.group(1)) < 1.4 and m.group(2) == "35", f"chi^2/dof about 1: {m and m.groups()}")
m = re.search(r"^    M_0\s+(\S+)\s+(\S+)\s+(\S+)\s+Nm$", out, re.M)
check(m and abs(float(m.group(1)) - 15275.7) < 0.1, f"M_0 before is the paper's exact 15275.7: {m and m.groups()}")
check("warning" not in out, f"a clean fit warns of nothing:\n{out}")
check(all(len(l) <= 80 for l in out.splitlines()[1:]), "fits 80 columns (but the file's name)")

# without apply nothing changes; with apply the values are the session's
rc, out, err = ev(f"fit law paper to {CSV} sigma sigma; show a")
check(re.search(r"^a = 1\.14 ", out, re.M), f"a unchanged without apply:\n{out[-300:]}")
rc, out, err = ev(f"fit law paper to {CSV} sigma sigma apply; show a c law")
a = re.search(r"^a = (\S+)", out, re.M)
check(a and abs(float(a.group(1)) - rows["a"][1]) < 1e-6 * rows["a"][1], f"apply sets a: {a and a.group(1)}")

# freeing b: flagged as not identifiable, not reported confidently
rc, out, err = ev(f"fit law paper to {CSV} sigma sigma free b")
check(rc == 0 and "warning: not identifiable" in out or "warning: b ended" in out,
      f"b is not determined by slips of 1 mm/s and more:\n{out}")
# Polach from its wet preset, C a and b all free: only their product is seen
rc, out, err = ev(f"fit law polach wet to {CSV} free pol_a pol_b")
check(rc == 0 and "warning: not identifiable" in out, f"polach C, a, b together:\n{out}")

# bad input
d = tempfile.mkdtemp()
def write(name, text):
    p = os.path.join(d, name)
    with open(p, "w") as f:
        f.write(text)
    return p
bad = write("bad.csv", "s [m/s], tau\n0.01, 0.3\n0.02, x3\n")
rc, out, err = ev(f"fit law paper to {bad}")
check(rc != 0 and f"{bad}:3: 'x3' in column tau is not a number" in err, f"non-numeric: {err}")
miss = write("miss.csv", "s [m/s], tau\n0.01, 0.3\n0.02\n")
rc, out, err = ev(f"fit law paper to {miss}")
check(rc != 0 and f"{miss}:3: 1 cell where the header names 2" in err, f"missing cell: {err}")
few = write("few.csv", "s [m/s], tau\n0.01, 0.3\n0.02, 0.31\n0.05, 0.3\n")
rc, out, err = ev(f"fit law paper to {few}")
check(rc != 0 and "3 points in the slip range, fewer than the 5 free parameters" in err, err)
unit = write("unit.csv", "s [rad/s], tau\n0.01, 0.3\n")
rc, out, err = ev(f"fit law paper to {unit}")
check(rc != 0 and "the slip column's unit [rad/s]: accepted m/s, mm/s, km/h" in err, err)
rc, out, err = ev(f"fit law paper to {CSV} sigma sd")
check(rc != 0 and "has no column 'sd': its columns are s, tau, sigma" in err, err)
rc, out, err = ev(f"fit law paper to {CSV} fix mu0")
check(rc != 0 and "fix needs parameters of the paper law" in err, err)
rc, out, err = ev(f"fit law table to {CSV}")
check(rc != 0 and "'table' is not a law that can be fitted: accepted paper, polach" in err, err)
rc, out, err = ev(f"fit law paper to {CSV} speed 3")
check(rc != 0 and "unexpected 'speed': accepted weights, sigma, fix, free, from, apply" in err, err)
rc, out, err = ev(f"fit law paper to {d}/none.csv")
check(rc != 0 and "cannot open" in err, err)
done("fit")
