"""branch onset through the real program: the table's values at Km = -10000
(the Hopf point 15138.61, the Neimark-Sacker point near 14919, the fold near
13506, the band), the CSV and JSON files with the same numbers, plot onset and
the combined plot branch; bad input refused with messages naming the value;
save replays every form of branch (steady, hopf, cycle with the limit cycle it
starts from, onset) to the same output."""
import csv
import json
import os
import re
import tempfile

from sslib import ev, run, eq, check, done

TMP = tempfile.mkdtemp()


def near(got, want, tol, what):
    check(got is not None and abs(got - want) <= tol, f"{what}: got {got}, want {want} +- {tol}")


def path(n):
    return os.path.join(TMP, n)


# ---- the table and the files -----------------------------------------------------------
# The second row, Km = 0, has no Hopf point (a row of seconds less): its row says so, in the
# table and in the file, and the Hopf curve is still continued over the whole range.
cmd = (f"branch onset M0 Km -10000 0 2 to {path('on.csv')}; "
       f"branch onset M0 Km -10000 0 2 to {path('on.json')}; plot onset to {path('on.png')}")
rc, out, err = ev(cmd, timeout=300)
eq((rc, err), (0, ""), "branch onset: status")
rows = [l.split() for l in out.splitlines() if l.split() and l.split()[0] in ("-10000", "0")]
check(len(rows) == 4, f"two rows twice:\n{out}")
check("Km = 0: no result: no Hopf point of the steady state for M0 in 7650 .. 30600" in out,
      f"the row without a Hopf point says so:\n{out}")
if rows:
    r = rows[0]
    near(float(r[1]), 15138.61, 0.01, "Hopf M0")
    eq(r[3], "subcritical", "criticality")
    near(float(r[4]), 14918.9, 7, "stable cycles from")
    eq(r[5], "Neimark-Sacker", "bounded by")
    near(float(r[7]), 13506, 1.5, "fold")
    near(float(r[8]), 219.7, 8, "band")
check("tangent construction's limit M0 = 2 m_R/u = 15275.7 Nm" in out, "the tangent M0 beside")
with open(path("on.csv")) as f:
    c = list(csv.DictReader(f))
eq(len(c), 2, "csv rows")
if c:
    near(float(c[0]["hopf [Nm]"]), 15138.61, 0.01, "csv Hopf")
    near(float(c[0]["stable_from [Nm]"]), 14918.9, 7, "csv stable from")
    eq(c[0]["stable_bound"], "Neimark-Sacker", "csv bound")
    eq(c[0]["status"], "ok", "csv status")
    eq((c[1]["Km [Nms/rad]"], c[1]["hopf [Nm]"], c[1]["status"]),
       ("0", "NaN", "no Hopf point of the steady state for M0 in 7650 .. 30600"), "csv: the row without")
with open(path("on.json")) as f:
    d = json.load(f)
eq((d["p1"], d["p2"]), ("M0", "Km"), "json parameters")
near(d["tangent_construction_M0"], 15275.7, 0.05, "json tangent M0")
check(len(d["hopf_curve"]) >= 3, "json: the continued Hopf curve")
if c and d["rows"]:
    eq(d["rows"][0]["fold"], float(c[0]["fold [Nm]"]), "json and csv hold the same fold")
check(os.path.getsize(path("on.png")) > 10000, "plot onset wrote a figure")

# ---- issue 25 item 6a: a cycle without stick is not stick-slip ---------------------------
# At Km -14000 the supercritical Hopf point's small cycle never sticks: the row
# names it an oscillation of the sliding drive with the interval where it is
# stable, has no stick-slip bound or band from it, and says that stick-slip
# begins irregularly above its Neimark-Sacker point.  (The second row, Km 0, has no Hopf
# point and costs nothing; at -13990 it cost as much as the first.)
rc, out, err = ev(f"branch onset M0 Km -14000 0 2 to {path('on14.csv')}", timeout=300)
eq((rc, err), (0, ""), "branch onset at Km -14000: status")
rows = [l.split() for l in out.splitlines() if l.split() and l.split()[0] == "-14000"]
check(len(rows) == 1, f"the row of Km -14000:\n{out}")
if rows:
    r = rows[0]
    near(float(r[1]), 15664.51, 0.01, "Km -14000: Hopf")
    eq(r[3], "supercritical", "Km -14000: criticality")
    eq((r[4], r[5]), ("-", "-"), "Km -14000: no stable stick-slip from the small cycle")
    lo, hi = (float(v) for v in r[6].split(".."))
    near(lo, 15664.51, 0.01, "Km -14000: without stick stable from the Hopf point")
    near(hi, 15671.0, 0.5, "Km -14000: without stick stable up to the NS point")
    eq(r[8], "-", "Km -14000: no band")
    eq(r[9], "irregular", "Km -14000: stick-slip begins irregularly")
text = " ".join(out.split())
for want in ["Km = -14000: the cycle born at the Hopf point never sticks there: an oscillation of "
             "the sliding drive, stable from M0 = 15664.51 to 15671.0",
             "(a Neimark-Sacker point); above M0 = 15671.0",
             "the drive sticks and slips irregularly", "periodic stick-slip from about 15"]:
    check(want in text, f"Km -14000 in words: {want!r} in\n{out}")
with open(path("on14.csv")) as f:
    c = list(csv.DictReader(f))
if c:
    eq((c[0]["stable_from [Nm]"], c[0]["stable_bound"]), (c[0]["hopf [Nm]"], "Hopf point"),
       "csv: the lowest stable cycle of any kind is the small one")
    eq((c[0]["sticking_from [Nm]"], c[0]["band [Nm]"], c[0]["onset"]), ("NaN", "NaN", "irregular"),
       "csv: no stick-slip band, an irregular onset")
    check("never sticks there" in c[0]["text"], "csv: the row in words")

# ---- bad input -------------------------------------------------------------------------
for cmd, want in [
    ("branch onset M0", "missing PARAM2"),
    ("branch onset M0 Km -2 -1", "missing N2"),
    ("branch onset M0 M0 1 2 3", "PARAM2 must differ"),
    ("branch onset M0 Km -1 -2 3", "expected FROM2 < TO2"),
    ("branch onset M0 Km -2 -1 1", "N2 = 1: expected a whole number from 2 to 200"),
    ("branch onset M0 Km -2 -1 2.5", "N2 = 2.5"),
    ("branch onset M0 rtol 1e-9 1e-8 2", "rtol cannot be continued"),
    ("branch onset M0 Km -2 -1 2 in 5 4", "expected FROM1 < TO1"),
    ("branch onset M0 Km -2e9 -1 2", "Km"),
    ("branch onset M0 Km -2 -1 2 to x.txt", "unknown extension"),
    ("plot onset to x.png", "no onset curve yet: use branch onset first"),
]:
    rc, out, err = ev(cmd)
    check(rc != 0 and want in err, f"{cmd!r}: status {rc}, message {err!r} should say {want!r}")

# ---- the bifurcation diagram: the steady branch with the cycles -------------------------
rc, out, err = ev(f"branch steady M0 13000 18000; set M0 17000; limitcycle; "
                  f"branch cycle M0 14500; plot branch to {path('bd.svg')}")
eq((rc, err), (0, ""), "plot branch with both: status")
with open(path("bd.svg")) as f:
    svg = f.read()
check(svg.count("stroke-dasharray") >= 2, "dashed unstable parts")
rc, out, err = ev(f"branch steady M0 13000 18000; plot branch to {path('bs.png')}")
eq((rc, err), (0, ""), "plot branch with the steady branch alone")

# ---- the branch from the Hopf point --------------------------------------------------------
rc, out, err = ev(f"branch cycle M0 15500 from hopf; save {path('h.ss')}", timeout=300)
eq((rc, err), (0, ""), "branch cycle from hopf: status")
check("Branch of cycles in M0 from 15136.64 to 15500 Nm" in out and "reached M0 = 15500" in out,
      f"from the Hopf point away and back up to 15500:\n{out[:400]}")
for want in ["wheel 2 starts sticking", "fold of cycles: the branch turns back at M0 = 13506"]:
    check(want in out, f"from hopf: {want!r}")
# located to about 0.05 Nm (14918.97 from the branch of the 17000 Nm cycle: test_orbit, bench_branch)
ns = re.search(r"Neimark-Sacker \(a complex pair on the unit circle\) at M0 = ([0-9.]+): "
               r"the cycle becomes stable", out)
check(ns is not None and abs(float(ns.group(1)) - 14918.95) < 0.2,
      f"from hopf: the Neimark-Sacker point near 14918.95: {ns.group(0) if ns else out[-600:]}")
with open(path("h.ss")) as f:
    check("\nbranch cycle M0 15500 from hopf\n" in f.read(), "save keeps branch cycle from hopf")

# ---- save replays every form -----------------------------------------------------------
session = ("set Km -5000; branch steady M0 13000 15000; branch hopf M0 Km -12000 -8000 3 in 10000 20000; "
           "set Km -10000; set M0 17000; run 0.5; limitcycle; branch cycle M0 16000 points 6; "
           "set M0 15300; branch onset M0 Km -10000 0 2")  # Km 0: no Hopf point, a cheap row
rc, out, err = ev(session + f"; save {path('s.ss')}", timeout=300)
eq((rc, err), (0, ""), "save: status")
with open(path("s.ss")) as f:
    saved = f.read()
for want in ["branch steady M0 13000 15000", "branch hopf M0 Km -12000 -8000 3 in 10000 20000",
             "\nrun 0.5\nlimitcycle\nbranch cycle M0 16000 points 6\n",
             "branch onset M0 Km -10000 0 2"]:
    check(want in saved, f"save keeps {want!r}:\n{saved}")
check("# branch" not in saved, f"nothing commented out:\n{saved}")
rc2, out2, err2 = run("-q", path("s.ss"), timeout=300)
eq((rc2, err2), (0, ""), "replay: status")


def tables(text):
    """The output without the timings (they differ between runs)."""
    return [l for l in text.splitlines() if not l.startswith("(") or "integrator steps" not in l]


# the replay prints what the session printed (the limit cycle once more, before its branch)
for want in ["Steady states continued in M0 from 13000 to 15000 Nm",
             "Branch of cycles in M0 from 17000 to 16000 Nm", "Onset of stick-slip in M0 over Km"]:
    a = [l for l in tables(out) if want in l]
    b = [l for l in tables(out2) if want in l]
    check(a and a == b[:len(a)], f"replay prints {want!r}: {a} / {b}")
def onset_rows(text):
    """The onset table's rows and its sentences of each row (the first line of each)."""
    t = tables(text)
    start = max((i for i, l in enumerate(t) if l.startswith("Onset of stick-slip in M0 over Km")),
                default=len(t))
    return [l for l in t[start:] if l.split()[:1] in (["-10000"], ["0"]) or l.startswith("  Km = ")]


check(len(onset_rows(out)) == 4 and "15138.61" in onset_rows(out)[0], f"the onset rows: {onset_rows(out)}")
eq(onset_rows(out2), onset_rows(out), "the onset rows replayed identically")
# and the rows of branch hopf at Km -10000 before them
orig = [l for l in tables(out) if l.split()[:1] in (["-10000"], ["0"])]
rep = [l for l in tables(out2) if l.split()[:1] in (["-10000"], ["0"])]
eq(rep[-len(orig):] if orig else rep, orig, "the rows at Km -10000 and 0 replayed identically")

# a branch from a limit cycle that is not the session's last: replayed after both cycles
# (the memo kept one limit cycle and wrote this branch commented out)
rc, out, err = ev(f"set M0 17000; limitcycle A; set M0 16000; limitcycle B; "
                  f"set M0 17000; branch cycle M0 16500 from A points 3; save {path('t.ss')}")
eq((rc, err), (0, ""), "save with an older start cycle: status")
with open(path("t.ss")) as f:
    saved = f.read()
check("\nlimitcycle A\nset M0 16000\nlimitcycle B\nset M0 17000\n"
      "branch cycle M0 16500 from A points 3\n" in saved and "# branch" not in saved,
      f"replayed after its start cycle:\n{saved}")
rc2, out2, err2 = run("-q", path("t.ss"), timeout=300)
eq((rc2, err2), (0, ""), "replay with an older start cycle: status")
a = [l for l in tables(out) if l.strip().startswith(("17000", "16500"))]
b = [l for l in tables(out2) if l.strip().startswith(("17000", "16500"))]
check(a and a == b, f"the replay gives the same branch:\n{a}\n{b}")

done("test_onset")
