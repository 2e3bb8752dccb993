"""The continuation command through the real program: `branch steady` prints
the Hopf point of the paper's drive (15138.61 Nm, 47.71 Hz) and no fold,
`branch hopf` the Hopf curve through the independently computed points and
the fold at Km = -5000; the CSV/JSON files hold the same numbers; bad input
is refused with a message naming the value; `save` replays the command."""
import csv
import json
import os
import tempfile

from sslib import ev, eq, check, done, run

TMP = tempfile.mkdtemp()


def near(got, want, tol, what):
    check(got is not None and abs(got - want) <= tol, f"{what}: got {got}, want {want} +- {tol}")


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


# ---- branch steady M0 10000 20000 ----------------------------------------------------
rc, out, err = ev("branch steady M0 10000 20000")
eq((rc, err), (0, ""), "branch steady: status")
check("Special points: 0 folds, 2 Hopf points" in out, f"special points counted:\n{out}")
rows = [l.split() for l in out.splitlines() if l.split()[:2] == ["1", "Hopf"]]
check(len(rows) == 1, f"the first special point is a Hopf point: {rows}")
if rows:
    w = rows[0]
    near(num(w[2]), 15138.61, 0.01, "Hopf M0")
    near(num(w[5]), 47.71, 0.005, "Hopf frequency")
    check(w[-3:] == ["stable", "->", "unstable"], f"it destabilises: {w}")
check("critical eigenvector" in out, "the critical eigenvector is printed")
check("Stuck state (s = 0): nowhere in this range" in out, "no stuck state above 2808 Nm")
# the compact table: both ends and the Hopf rows, stable below, unstable above
table = [l.split() for l in out.splitlines() if l.startswith("    ") and l.split() and num(l.split()[0])]
xs = [num(r[0]) for r in table]
check(len(table) >= 10 and xs[0] == 10000 and xs[-1] == 20000, f"table from 10000 to 20000: {xs}")
check(table and table[0][5] == "stable" and table[-1][5] == "unstable", "verdicts at the ends")
check(any(r[-1] == "Hopf" and r[5] == "critical" for r in table), "the Hopf row is marked")

# files: the same numbers
jpath, cpath = os.path.join(TMP, "b.json"), os.path.join(TMP, "b.csv")
rc, out2, err = ev(f"branch steady M0 10000 20000 to {jpath}; branch steady M0 10000 20000 to {cpath}")
eq((rc, err), (0, ""), "branch steady to FILE: status")
with open(jpath) as f:
    d = json.load(f)
eq(d["param"], "M0", "json param")
hopf = [s for s in d["special"] if s["kind"] == "Hopf"]
check(len(hopf) == 2, f"json: two Hopf points: {hopf}")
if hopf:
    near(hopf[0]["x"], 15138.61, 0.01, "json Hopf M0")
    near(hopf[0]["freq"], 47.71, 0.005, "json Hopf frequency")
    near(hopf[0]["eig_re"], 0, 1e-8, "json Hopf Re")
    check(len(hopf[0]["vec_re"]) == 5, "json eigenvector")
with open(cpath) as f:
    rows = list(csv.reader(f))
check(rows[0][:4] == ["branch", "dir", "point", "M0 [Nm]"], f"csv header {rows[0]}")
marked = [r for r in rows[1:] if r[-1] == "Hopf"]
check(len(marked) == 2, f"csv: two Hopf rows: {marked}")
if marked:
    near(num(marked[0][3]), 15138.61, 0.01, "csv Hopf M0")

# a range below the boundary: no special point at all
rc, out, err = ev("branch steady M0 10000 14000")
eq((rc, err), (0, ""), "branch steady below: status")
check("Special points: none" in out, f"none below the boundary:\n{out}")

# Km = -5000: the fold is a fold
rc, out, err = ev("set Km -5000; branch steady M0 13000 15000")
eq((rc, err), (0, ""), "branch steady Km -5000: status")
folds = [l.split() for l in out.splitlines() if len(l.split()) > 2 and l.split()[1] == "fold"
         and l.split()[0].isdigit()]
check(len(folds) == 2, f"two folds: {folds}")
if folds:
    near(num(folds[0][2]), 13459.96, 0.01, "fold M0")
    eq(folds[0][5], "-", "a fold has no frequency")

# the stuck state's interval
rc, out, err = ev("branch steady M0 -5000 5000")
check("Stuck state (s = 0): exists for M0 from -2808.21917808" in out and "stable" in out,
      f"stuck interval:\n{out[-300:]}")

# ---- branch hopf M0 Km -20000 -5000 4 -----------------------------------------------
rc, out, err = ev("branch hopf M0 Km -20000 -5000 4")
eq((rc, err), (0, ""), "branch hopf: status")
pts = []
for l in out.splitlines():
    w = l.split()
    if len(w) == 9 and w[1] in ("Hopf", "fold") and num(w[0]) is not None:
        pts.append(w)
first = {num(w[0]): num(w[5]) for w in pts if w[1] == "Hopf" and w[3] == "1" and w[4] == "1"}
near(first.get(-20000.0), 16452.55, 0.01, "Hopf at Km -20000")
near(first.get(-10000.0), 15138.61, 0.01, "Hopf at Km -10000")
near(first.get(-5000.0), 14481.15, 0.01, "Hopf at Km -5000")
check(-15000.0 in first, "a Hopf point at Km -15000")
second = [num(w[5]) for w in pts if w[0] == "-10000" and w[1] == "Hopf" and w[3] == "1" and w[4] == "2"]
check(len(second) == 1, f"the second crossing at Km -10000: {second}")
if second:
    near(second[0], 69106.697, 0.001, "second Hopf at Km -10000")
fold = [num(w[5]) for w in pts if w[0] == "-5000" and w[1] == "fold" and w[4] == "1"]
check(len(fold) == 1, f"the fold at Km -5000: {fold}")
if fold:
    near(fold[0], 13459.96, 0.01, "fold at Km -5000")
check(all(w[0] == "-5000" for w in pts if w[1] == "fold"), "folds only on the row Km -5000")
# the continued curves: the first Hopf point of every row lies on one curve
curves = {w[8] for w in pts if w[1] == "Hopf" and w[3] == "1" and w[4] == "1"}
eq(len(curves), 1, f"one continued curve through the rows' first Hopf points: {curves}")
dev = [l for l in out.splitlines() if l.startswith("row's point and its curve on that row:")]
check(dev and num(dev[0].split(":")[1].split()[0]) < 1e-6, f"curves agree with the rows: {dev}")
# the two folds of Km = -5000 lie on one fold curve, which turns at the cusp
fc = {w[8] for w in pts if w[1] == "fold"}
eq(len(fc), 1, f"one fold curve through both folds: {fc}")
crow = [l.split() for l in out.splitlines() if len(l.split()) > 2 and l.split()[1] == "fold"
        and l.split()[0].isdigit() and ".." in l]
check(len(crow) == 1 and num(crow[0][3]) is not None and -7430 < num(crow[0][3]) < -7420,
      f"the fold curve reaches down to the cusp near Km = -7428: {crow}")

hpath = os.path.join(TMP, "h.csv")
rc, out, err = ev(f"branch hopf M0 Km -20000 -5000 4 to {hpath}")
eq((rc, err), (0, ""), "branch hopf to FILE: status")
with open(hpath) as f:
    rows = list(csv.DictReader(f))
h1 = [r for r in rows if r["kind"] == "Hopf" and r["mode"] == "1" and r["crossing"] == "1"]
eq(len(h1), 4, "csv: the first Hopf point on each row")
if h1:
    near(num(h1[0]["M0 [Nm]"]), 16452.55, 0.01, "csv Hopf at Km -20000")

# ---- bad input -------------------------------------------------------------------------
for cmd, want in [
    ("branch", "missing sub-command"),
    ("branch cyc M0 1", "unknown sub-command 'cyc'; accepted steady, hopf, cycle"),
    ("branch cycle M0 1 2", "unexpected '2'; usage: branch cycle PARAM TO"),
    ("branch steady M0 20000 10000", "expected FROM < TO"),
    ("branch steady rtol 1e-9 1e-8", "rtol: steady states cannot be continued"),
    ("branch steady M00 1 2", "M00"),
    ("branch steady M0 1 2e7", "out of range"),
    ("branch steady M0 1", "missing TO"),
    ("branch steady M0 1 2 to x.txt", "unknown extension"),
    ("branch hopf M0 M0 1 2 3", "PARAM2 must differ"),
    ("branch hopf M0 Km -2 -1 0", "N2 = 0"),
    ("branch hopf M0 Km -2 -1 2 in 5 4", "expected FROM1 < TO1"),
]:
    rc, out, err = ev(cmd)
    check(rc != 0 and want in err, f"{cmd!r}: status {rc}, message {err!r} should say {want!r}")

# every sub-command's usage in its messages is its form of the table's usage
# (the one the help, doc/commands.md and the manual page show), not a copy:
# branch cycle's once said [to FILE.csv|FILE.json] where the table says [to FILE]
rc, ref, err = run("--print-reference", "json")
eq(rc, 0, "--print-reference json: status")
table = next(c for c in json.loads(ref)["commands"] if c["name"] == "branch")["usage"]
forms = {f.split()[1]: f.split("  (")[0] for f in table.split(" | ")}
eq(sorted(forms), ["cycle", "hopf", "lpc", "ns", "onset", "pd", "steady"], "the table's branch forms")
for cmd, sub in [("branch steady M0 1 2 x", "steady"), ("branch steady M0", "steady"),
                 ("branch hopf M0 Km 1 2 3 x", "hopf"), ("branch hopf M0", "hopf"),
                 ("branch onset M0 Km -2 -1 2 x", "onset"), ("branch cycle M0 1 x", "cycle")]:
    rc, out, err = ev(cmd)
    line = err.splitlines()[0] if err else ""
    used = line.split("; usage: ", 1)[1].split(" (e.g.")[0] if "; usage: " in line else None
    check(rc != 0 and used == forms.get(sub),
          f"{cmd!r}: usage {used!r}, the table's {forms.get(sub)!r}")

# ---- save replays it ---------------------------------------------------------------------
spath = os.path.join(TMP, "s.ss")
rc, out, err = ev(f"set Km -5000; branch steady M0 13000 15000; save {spath}")
eq((rc, err), (0, ""), "save: status")
with open(spath) as f:
    saved = f.read()
check("branch steady M0 13000 15000" in saved, f"save keeps the command:\n{saved}")

# ---- a branch of cycles through a change of the modes on the section that adds
# a free coordinate (wheel 2 stuck -> sliding at wheel 1's stick entry, near
# 15246 Nm): the predictor must take the new number of unknowns (it kept the
# old one and lost the branch at once, "M0 = 2.8e-322").  Upward from the 6 Hz
# cycle at 15243 Nm the branch reaches 15300 Nm on the paper's cycle.
rc, out, err = ev("set M0 15243; run 20; limitcycle; branch cycle M0 15300 points 30")
eq((rc, err), (0, ""), "branch cycle through a section mode change: status")
check("reached M0 = 15300" in out, f"the branch reaches 15300:\n{out}")
check("wheel 2 stuck -> sliding forward there (continued)" in out,
      f"the mode change on the section is crossed and named:\n{out}")
rows = []
for l in out.splitlines():
    w = l.split()
    if len(w) >= 7 and num(w[0]) and num(w[1]) and w[5] in ("stable", "unstable"):
        rows.append((num(w[0]), num(w[1])))
check(len(rows) >= 10, f"rows of the branch: {rows}")
# it ends on its target, with the paper's cycle there: period 0.1658229 s
# (shooting, test_orbit; printed to 6 digits)
check(rows and rows[-1][0] == 15300, f"the branch ends at 15300: {rows[-3:]}")
if rows:
    near(rows[-1][1], 0.1658229, 2e-6, "period of the branch's last point, at 15300")
check(all(r[1] > 0.16 and r[1] < 0.18 for r in rows), f"the 6 Hz cycle all along: {rows}")

done("test_branch")
