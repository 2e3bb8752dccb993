"""The analysis commands through the real program: characteristic,
equilibria, limitcycle, sweep and fatigue print the paper's numbers (with
stated tolerances), write CSV/JSON that hold the same numbers, give identical
results whatever the thread count or sharding, and refuse bad input with a
message naming the value, leaving the session as it was."""
import csv
import io
import json
import os
import re
import tempfile

from sslib import ev, eq, check, first_line, done

TMP = tempfile.mkdtemp()


def near(got, want, tol, what):
    check(got is not None and abs(got - want) <= tol, f"{what}: got {got}, want {want} +- {tol}")


def row_of(out, name):
    """The numbers of the row whose first word is name."""
    for line in out.splitlines():
        w = line.split()
        if w and w[0] == name:
            return w
    return None


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


# ---- characteristic ----------------------------------------------------------------
rc, out, err = ev("characteristic")
eq((rc, err), (0, ""), "characteristic: status")
# columns: quantity, meaning..., unit, exact, paper-rounded, paper (the last three)
cols = {}
for name in ["w_M", "m_M", "w_I", "m_I", "slope", "intercept", "m_R", "k0", "M0", "Km"]:
    w = row_of(out, name)
    check(w is not None, f"characteristic prints a row {name}")
    cols[name] = tuple(num(x) for x in w[-3:]) if w else (None, None, None)
ex = {k: v[0] for k, v in cols.items()}
rd = {k: v[1] for k, v in cols.items()}
pp = {k: v[2] for k, v in cols.items()}
# the paper's values (eqs 1-9) in the paper column ...
near(pp["w_M"], 3.24, 1e-9, "paper w_M")
near(pp["m_M"], 25231, 0, "paper m_M")
near(pp["slope"], -49483, 0, "paper slope")
near(pp["intercept"], 188223, 0, "paper intercept (the typo, as printed)")
near(pp["m_R"], 27877, 0, "paper m_R")
near(pp["k0"], -66150, 0, "paper k0")
near(pp["M0"], 15275, 0, "paper M0")
near(pp["Km"], -9931, 0, "paper Km")
# ... reproduced by the paper-rounded construction
near(rd["w_M"], 3.24, 1e-9, "rounded w_M")
near(rd["m_M"], 25231, 0.5, "rounded m_M")
near(rd["slope"], -49483, 0.5, "rounded slope")
near(rd["intercept"], 186223, 0.5, "rounded intercept (the typo corrected)")
near(rd["m_R"], 27877, 0.5, "rounded m_R")
near(rd["k0"], -66150, 0.05, "rounded k0")
near(rd["M0"], 15275, 1, "rounded M0")
near(rd["Km"], -9931, 1, "rounded Km")
# the exact construction: M at (3.2359, 25231), k0 -73792, which differs
near(ex["w_M"], 3.2359, 1e-4, "exact w_M")
near(ex["m_M"], 25231, 1, "exact m_M")
near(ex["slope"], -49483, 1, "exact slope")
near(ex["m_R"], 27878.2, 0.1, "exact m_R")
near(ex["k0"], -73792, 1, "exact k0")
near(ex["M0"], 15275.7, 0.1, "exact M0")
near(ex["Km"], -11078, 1, "exact Km")
check(ex["k0"] is not None and abs(ex["k0"] - rd["k0"]) > 5000, "exact and rounded k0 differ")
check("Why the columns differ:" in out, "characteristic: the reasons are printed")
reasons = out.split("Why the columns differ:", 1)[-1]
check(re.search(r"^  k0 .*-0\.04", reasons, re.M) is not None, "a reason for k0 (the 0.04 interval)")
check("188223" in reasons and "typo" in reasons, "the eq 2 intercept typo is explained")
# one variant alone
rc, out, err = ev("characteristic paper")
eq((rc, err), (0, ""), "characteristic paper: status")
w = row_of(out, "k0")
near(num(w[1]) if w else None, -66150, 0.05, "characteristic paper: k0")
rc, out, err = ev("characteristic exact")
w = row_of(out, "k0")
near(num(w[1]) if w else None, -73792, 1, "characteristic exact: k0")
# files hold the same numbers
js, cs = os.path.join(TMP, "char.json"), os.path.join(TMP, "char.CSV")
rc, out, err = ev(f"characteristic to {js}; characteristic to {cs}")
eq((rc, err), (0, ""), "characteristic to FILE: status")
with open(js) as f:
    J = json.load(f)
check(J["paper_case"] is True, "json: paper case")
jr = {r["name"]: r for r in J["rows"]}
near(jr["k0"]["paper_rounded"], -66150, 1e-6, "json: rounded k0")
near(jr["k0"]["exact"], ex["k0"], 0.05, "json: exact k0 as printed")
near(jr["M0"]["paper"], 15275, 0, "json: paper M0")
near(J["exact"]["m_M"], 25231, 1, "json: exact m_M")
near(J["paper_rounded"]["Km"], -9931, 1, "json: rounded Km")
check(jr["intercept"]["reason"].find("typo") >= 0, "json: the reason travels along")
with open(cs) as f:
    C = {r["name"]: r for r in csv.DictReader(f)}
near(float(C["k0"]["paper_rounded"]), -66150, 1e-6, "csv: rounded k0")
near(float(C["Km"]["exact"]), ex["Km"], 0.05, "csv: exact Km")
near(float(C["m_R"]["paper"]), 27877, 0, "csv: paper m_R")
# setmotor: the construction's line becomes M0, Km
rc, out, err = ev("characteristic setmotor; show M0 Km")
eq((rc, err), (0, ""), "characteristic setmotor: status")
m = re.search(r"^M0 = (\S+) Nm", out, re.M)
k = re.search(r"^Km = (\S+) ", out, re.M)
near(float(m.group(1)) if m else None, J["exact"]["M0"], 1e-9, "setmotor sets M0 = exact 2 m_R/u")
near(float(k.group(1)) if k else None, J["exact"]["Km"], 1e-9, "setmotor sets Km = exact 2 k0/u^2")
check("setmotor: set M0 = 15275.7 Nm" in out, f"setmotor says what it set: {out[-300:]!r}")
rc, out, err = ev("characteristic paper setmotor; show M0 Km")
m = re.search(r"^M0 = (\S+) Nm", out, re.M)
k = re.search(r"^Km = (\S+) ", out, re.M)
near(float(m.group(1)) if m else None, 15275.07, 0.01, "paper setmotor: M0")
near(float(k.group(1)) if k else None, -9930.57, 0.01, "paper setmotor: Km")
# not the paper's curve: no paper column; no maximum: a clear error
rc, out, err = ev("set v 3; characteristic")
check(rc == 0 and "no paper column" in out, "characteristic for v = 3: no paper column")
rc, out, err = ev("set c 0; characteristic")
check(rc == 1 and "no maximum" in err, f"characteristic with c = 0: {err!r}")

# ---- equilibria --------------------------------------------------------------------


def states(out):
    """The rows of the state table: (kind, branch, slip, residual, verdict)."""
    res = []
    for line in out.splitlines():
        w = line.split()
        if len(w) == 11 and w[0].isdigit() and w[1] in ("forward", "backward", "stuck"):
            res.append((w[1], w[2], float(w[3]), float(w[8]), w[10]))
    return res


rc, out, err = ev("equilibria")
eq((rc, err), (0, ""), "equilibria: status")
st = states(out)
eq([(a, b, v) for a, b, _, _, v in st], [("forward", "descending", "unstable")],
   "paper case: one forward state on the descending branch, unstable")
if st:
    near(st[0][2], 0.02554, 1e-5, "paper case: slip")
    check(abs(st[0][3]) < 1e-6, f"paper case: residual ~0 Nm ({st[0][3]})")
check(re.search(r"^\s+1\s+28\.199\s+298\.10\d\s+47\.444", out, re.M) is not None,
      "paper case: the least stable pair at 28.2 +- 298.1i 1/s, 47.44 Hz")
rc, out, err = ev("set M0 10000; equilibria")
st = states(out)
eq([(a, b, v) for a, b, _, _, v in st], [("forward", "ascending", "stable")],
   "M0 = 10000: one stable state on the ascending branch")
# three states: a shallow motor line (Km = -1000) cuts the rise and twice the
# convex tail (the constructed case of tests/analysis/test_equilibria.c)
js = os.path.join(TMP, "eq.json")
rc, out, err = ev(f"set M0 8000 Km -1000; equilibria to {js}")
st = states(out)
eq([(a, b, v) for a, b, _, _, v in st],
   [("forward", "ascending", "stable"), ("forward", "descending", "unstable"),
    ("forward", "descending", "unstable")], "M0 = 8000, Km = -1000: three states")
with open(js) as f:
    J = json.load(f)
eq(J["n"], 3, "json: three states")
eq(len(J["states"][1]["eigenvalues"]), 5, "json: five eigenvalues per sliding state")
for i, s in enumerate(J["states"]):
    if i < len(st):
        near(s["s"], st[i][2], 1e-6 * max(1, abs(s["s"])), f"json: slip of state {i + 1}")
# stuck: (u/2) M0 inside the static bound
rc, out, err = ev("set M0 2000 Km -1000; equilibria")
# margin r Q tau0 - (u/2) M0 = 5125 - 3650 Nm
check(re.search(r"^\s+1\s+stuck\s", out, re.M) is not None and
      "static margin r Q tau0 - (u/2)|M0| = 1475.0 Nm" in " ".join(out.split()),
      f"M0 = 2000: the stuck state with its margin: {out!r}")
# none: a motor stronger than any friction (u/2 M0 above r Q tau_max, Km = 0)
rc, out, err = ev("set M0 40000 Km 0; equilibria")
check(rc == 0 and "none:" in out and "every root lies there" in out,
      f"no steady state is said plainly: {out!r}")
# Issue 11 item 2: the root at s = 14.7 m/s, beyond the old 10 m/s cap, is found;
# and where nothing bounds the slip of a root, "none" is "none in the range searched"
rc, out, err = ev("set M0 20000 Km -200; equilibria")
check(rc == 0 and re.search(r"^\s+1\s+forward\s+descending\s+14\.71\d", out, re.M) is not None,
      f"M0 20000 Km -200: the state at 14.7 m/s: {out!r}")
rc, out, err = ev("set c 0 Km 200 M0 1e5; equilibria")
check(rc == 0 and "none:" not in out and "none found in |s| <= 10 m/s, the range searched" in out,
      f"an incomplete search is not called none: {out!r}")

# ---- limitcycle --------------------------------------------------------------------
js = os.path.join(TMP, "cyc.json")
rc, out, err = ev(f"run 10; limitcycle to {js}")
eq((rc, err), (0, ""), "limitcycle after run 10: status")
m = re.search(r"period\s+(\S+) s", out)
near(float(m.group(1)) if m else None, 0.1658229, 3e-7, "limit cycle period (shooting)")
check("Limit cycle M0=15300: stable cycle" in out, "the cycle is periodic and stable")
m = re.search(r"(\d+) iterations?, residual (\S+) \(tolerance (\S+)\)", out)
check(m is not None and 1 <= int(m.group(1)) <= 8 and float(m.group(2)) <= float(m.group(3)),
      "Newton's iterations and residual are reported, below the tolerance")
m = re.search(r"free \|mu\| = (\S+):", out)
near(float(m.group(1)) if m else None, 0.548, 2e-3, "the largest free Floquet multiplier")
check("2 x 0 (locked" in out, "two locked multipliers: both wheels stick on the cycle")
m = re.search(r"stuck\s+wheel 1 (\S+) %", out)
check(m is not None and float(m.group(1)) > 0, "wheel 1 sticks part of the cycle")
check("Limit cycle M0=15300" in out, "the default label")
w = row_of(out, "Mshaft")
check(w is not None and len(w) >= 5, "the series table has Mshaft")
with open(js) as f:
    J = json.load(f)
check(J["converged"] is True and J["label"] == "M0=15300" and J["verdict"] == "stable cycle",
      "json: converged, label, verdict")
near(J["period"], 0.1658229, 3e-7, "json: period")
near(J["mu_max"], 0.548, 2e-3, "json: largest free multiplier")
check(len(J["multipliers"]) == 5 and sum(m["kind"] == "locked" for m in J["multipliers"]) == 2,
      "json: five multipliers of the reduced monodromy, two locked")
check(J["section_state"]["z1"] == 0 and J["section_state"]["mode1"] == 0,
      "json: the section state is a stick entry of wheel 1")
check([e["kind"] for e in J["events"]].count("stick") == 3, "json: three stick entries a period")
# stick events of wheel 1 in the last cycle: their spacing is the period
rc, out2, err = ev("run 10; events")
t1 = [float(l.split()[1]) for l in out2.splitlines()
      if len(l.split()) > 3 and l.split()[2] == "1" and l.split()[3] == "stick"]
check(len(t1) > 3, "wheel 1 sticks in the run")
if len(t1) > 3:
    near(J["period"], t1[-1] - t1[-2], 1e-6, "period = spacing of the last stick events")
rc, out, err = ev("run 10; limitcycle mine to " + os.path.join(TMP, "cyc.csv"))
check(rc == 0 and "Limit cycle mine" in out, "a label")
with open(os.path.join(TMP, "cyc.csv")) as f:
    rows = list(csv.DictReader(f))
check(any(r["series"] == "Mshaft" and r["label"] == "mine" for r in rows), "csv: series rows")
# a stable case has no cycle
rc, out, err = ev("set M0 10000; run 3; limitcycle")
check(rc == 1 and "no limit cycle" in err, f"limitcycle at a stable state: {err!r}")
# the exact limiting line is (just) stable: the oscillation decays, and is called so
rc, out, err = ev("characteristic setmotor; run 2; limitcycle")
check(rc == 1 and "no limit cycle" in err and "steady state" in err,
      f"a decaying transient is not a cycle: {err!r}")
# without a run: from the parameters' initial state
rc, out, err = ev("set M0 17000; limitcycle until 10")
check(rc == 0 and "Limit cycle M0=17000: stable cycle" in out, "limitcycle without a run")
m = re.search(r"period\s+(\S+) s", out)
near(float(m.group(1)) if m else None, 0.0244571, 1e-7, "M0 = 17000: period")
# an irregular attractor is not periodic, and the exponent says chaos
rc, out, err = ev("set M0 15150; limitcycle")
check(rc == 1 and "not periodic" in err and "chaotic" in err, f"M0 = 15150: {err!r}")
# an unstable cycle is found and called unstable; fatigue refuses it
rc, out, err = ev("set M0 15200; limitcycle; fatigue cycle")
check("Limit cycle M0=15200: unstable cycle" in out and "UNSTABLE" in out,
      f"M0 = 15200: an unstable cycle: {out[:300]!r}")
check(rc == 1 and "is unstable" in err, f"fatigue refuses an unstable cycle: {err!r}")

# ---- branch cycle --------------------------------------------------------------------
js = os.path.join(TMP, "branch.json")
rc, out, err = ev(f"set M0 17000; limitcycle; branch cycle M0 14800 to {js}")
eq((rc, err), (0, ""), "branch cycle: status")
check("Neimark-Sacker" in out and "reached M0 = 14800" in out, f"branch cycle: {out[-600:]!r}")
with open(js) as f:
    J = json.load(f)
ns = [sp for sp in J["special"] if sp["kind"] == "Neimark-Sacker"]
check(len(ns) == 1 and 14912 < ns[0]["value"] < 14925, f"json: one Neimark-Sacker near 14919: {ns}")
vals = [pt["value"] for pt in J["points"]]
check(vals[0] == 17000 and vals[-1] <= 14800 and all(a > b for a, b in zip(vals, vals[1:])),
      "json: the points run from 17000 down past 14800")
check(all((pt["stability"] == "stable") == (pt["value"] > 14919) for pt in J["points"]),
      "json: stable above the Neimark-Sacker point, unstable below")
for cmds, want in [
    ("branch cycle M0 14000", "-e:1: branch: no limit cycle for the current parameters: use limitcycle first, or start at the Hopf point with from hopf"),
    ("branch steep M0 1", "-e:1: branch: unknown sub-command 'steep'; accepted steady, hopf, cycle, lpc, ns, pd, onset"),
    ("set M0 17000; limitcycle; branch cycle friction 1", "-e:1: branch: friction is not a real-valued parameter: it cannot be continued"),
    ("set M0 17000; limitcycle; branch cycle M0 17000", "-e:1: branch: continuation to M0 = 17000: expected a value other than the start's 17000"),
]:
    rc, out, err = ev(cmds)
    eq((rc, first_line(err)), (1, want), f"error for {cmds!r}")

# ---- sweep -------------------------------------------------------------------------


def sweep_rows(out):
    return [l for l in out.splitlines() if re.match(r"^\s+1[56]\d{3}\.\d\s", l)]


a, b = os.path.join(TMP, "t1.csv"), os.path.join(TMP, "t2.csv")
rc, out, err = ev(f"sweep M0 15000 16000 5 threads 1 to {a}")
eq((rc, err), (0, ""), "sweep: status")
eq(len(sweep_rows(out)), 5, "sweep M0 15000 16000 5: five rows")
rc, out2, err = ev(f"sweep M0 15000 16000 5 threads 2 to {b}")
with open(a, "rb") as f:
    A = f.read()
with open(b, "rb") as f:
    B = f.read()
eq(A, B, "threads 1 and threads 2 give byte-identical CSV")
eq(out, out2.replace(b, a), "and the same printed table")
parts = []
for k in (1, 2):
    p = os.path.join(TMP, f"s{k}.csv")
    rc, o, err = ev(f"sweep M0 15000 16000 5 shard {k}/2 to {p}")
    eq((rc, err), (0, ""), f"shard {k}/2: status")
    with open(p, "rb") as f:
        parts.append(f.read())
eq(parts[0] + parts[1], A, "shards 1/2 and 2/2 concatenated equal the whole sweep")
rows = list(csv.DictReader(io.StringIO(A.decode())))
eq([float(r["M0 [Nm]"]) for r in rows], [15000, 15250, 15500, 15750, 16000], "csv: grid values")
sig = [float(r["sigma [1/s]"]) for r in rows]
eq(list(rows[0])[:11], ["index", "M0 [Nm]", "done", "n_eq", "n_stable", "kind", "branch", "s [m/s]",
                        "sigma [1/s]", "freq [Hz]", "verdict"], "csv: the header carries units")
check(sig[0] < 0 < sig[1], f"sigma changes sign between 15000 and 15250: {sig}")
m = re.search(r"Stability boundary: M0 = (\S+) Nm \(bracket (\S+) \.\. (\S+),", out)
check(m is not None, "the boundary is printed")
if m:
    x, lo, hi = map(float, m.groups())
    check(15000 < lo <= x <= hi < 15250, f"the boundary {x} lies between the points {lo}..{hi}")
    check(hi - lo <= 1e-4 * 1.01, "the bracket is within the tolerance")
    near(x, 15138.61, 0.01, "the boundary")
    fm = re.search(r"a mode at (\S+) Hz crosses Re = 0", out)
    near(float(fm.group(1)) if fm else None, 47.7, 0.1, "the unstable mode's frequency")
# the boundary agrees with equilibria on either side
if m:
    rc, o1, _ = ev(f"set M0 {lo - 0.01}; equilibria")
    rc, o2, _ = ev(f"set M0 {hi + 0.01}; equilibria")
    eq([s[4] for s in states(o1)] + [s[4] for s in states(o2)], ["stable", "unstable"],
       "equilibria: stable just below the boundary, unstable just above")
# JSON and a map
js = os.path.join(TMP, "map.json")
rc, out, err = ev(f"sweep M0 14000 17000 4 Km -12000 -8000 3 threads 2 to {js}")
eq((rc, err), (0, ""), "a map: status")
with open(js) as f:
    J = json.load(f)
eq((J["total"], len(J["points"]), J["partial"]), (12, 12, False), "json: 12 points, complete")
eq([p["verdict"][0] for p in J["points"]], list("SSUUSSUUSUUU".replace("S", "s").replace("U", "u")),
   "json: the map's verdicts")
check("SSUU" in out and "SUUU" in out, "the printed character map")
# a transient per point
cs = os.path.join(TMP, "tr.csv")
rc, out, err = ev(f"sweep M0 15000 17000 2 transient 2 settle 1 series w1 Mshaft to {cs}")
eq((rc, err), (0, ""), "sweep with transients: status")
with open(cs) as f:
    R = list(csv.DictReader(f))
check(float(R[0]["w1_max [rad/s]"]) - float(R[0]["w1_min [rad/s]"]) < 1e-5,
      "M0 = 15000: steady after 1 s")
check("Mshaft_max [Nm]" in R[0], f"csv: units of every series: {list(R[0])}")
check(float(R[1]["stick1"]) > 0 and 0.02 < float(R[1]["period [s]"]) < 0.03,
      f"M0 = 17000: sticks, period ~0.0245 s: {R[1]}")

# ---- fatigue -----------------------------------------------------------------------
js = os.path.join(TMP, "fat.json")
rc, out, err = ev(f"run 10; limitcycle; fatigue to {js}")
eq((rc, err), (0, ""), "fatigue: status")
check("over the limit cycle M0=15300" in out, "fatigue defaults to the last cycle")
check("placeholder" in out, "the S-N curve is said to be a placeholder")
m = re.search(r"= (\S+) per second", out)
dps = float(m.group(1)) if m else None
check(dps is not None and dps > 0, f"a positive damage per second: {dps}")
# from the cycle's exact turning points (3.215e-8 on the 1e-3 s grid before)
near(dps, 3.242e-8, 0.002e-8, "damage per second of the M0 = 15300 cycle")
m = re.search(r"life:\s+(\S+) h", out)
check(m is not None and 0 < float(m.group(1)) < 1e12, "a finite life in hours")
with open(js) as f:
    J = json.load(f)
near(sum(b["cycles"] for b in J["bins"]), J["damage"]["cycles"], 1e-9, "bin counts sum to the cycles")
near(sum(c[2] for c in J["cycles"]), J["damage"]["cycles"], 1e-9, "the cycles' counts too")
near(sum(b["damage"] for b in J["bins"]), J["damage"]["damage"], 1e-9 * J["damage"]["damage"],
     "bin damages sum to the Miner sum")
near(J["damage"]["per_second"], dps, 1e-3 * dps, "json: damage per second as printed")
near(J["sn_curve"]["stress_per_unit"], 16 / (3.141592653589793 * 0.16 ** 3), 1e-6, "json: d = 0.16 m")
w = row_of(out, "all")
near(num(w[1]) if w else None, J["damage"]["cycles"], 1e-9, "the printed total of the cycle column")
# the whole run, and a window, with another curve
rc, out, err = ev("run 10; limitcycle; fatigue run k 3 Sref 80 Nref 1e6 d 0.18 bins 4")
check(rc == 0 and "over the whole last run" in out and "N = 1e+06 (80 MPa / S)^3" in out,
      "fatigue run with another S-N curve")
rc, out, err = ev("run 10; fatigue")
check(rc == 0 and "over the whole last run" in out, "no cycle analysed: the whole run")
rc, out, err = ev("run 10; limitcycle; set M0 15400; run 5; fatigue")
check(rc == 0 and "over the whole last run" in out, "a cycle of other parameters is not used")
rc, out, err = ev("set M0 17000; limitcycle; fatigue")
check(rc == 0 and "over the limit cycle M0=17000" in out, "fatigue on a cycle needs no run")
rc, out, err = ev("run 10; fatigue from 5 to 10 bins 3")
check(rc == 0 and "t = 5.0000 .. 10.0000 s" in out, "a window")

# ---- bad input ---------------------------------------------------------------------
CASES = [
    ("sweep M1 1 2 3", "-e:1: sweep: unknown parameter 'M1': did you mean M0? (show params lists them)"),
    ("sweep M0 15000 16000 5 Kmm 1 2 3", "-e:1: sweep: unknown parameter 'Kmm': did you mean Km? (show params lists them)"),
    ("sweep M0 15000 16000 0", "-e:1: sweep: N (points) = 0: expected a whole number from 1 to 100000"),
    ("sweep M0 15000 16000 2.5", "-e:1: sweep: N (points) = 2.5: expected a whole number from 1 to 100000"),
    ("sweep M0 15000 15000 3", "-e:1: sweep: FROM = TO = 15000 with 3 points would compute one point 3 times: give N = 1 or a range"),
    ("sweep M0 15000 16000 5 shard 3/2", "-e:1: sweep: shard '3/2': expected K/N with 1 <= K <= N (part K of N, e.g. 1/4)"),
    ("sweep M0 15000 16000 5 shard 0/2", "-e:1: sweep: shard '0/2': expected K/N with 1 <= K <= N (part K of N, e.g. 1/4)"),
    ("sweep M0 15000 16000 5 to file.txt", "-e:1: sweep: to 'file.txt': unknown extension '.txt'; accepted .csv and .json"),
    ("sweep M0 15000 16000 5 threads 0", "-e:1: sweep: threads K = 0: expected a whole number from 1 to 1024"),
    ("sweep M0 1e9 2 3", "-e:1: sweep: M0 = 1e+09 Nm is out of range: accepted [-1e+07, 1e+07]"),
    ("sweep M0 15000 16000 5 settle 3", "-e:1: sweep: settle needs transient T (the settling time of each transient)"),
    ("sweep friction 0 1 2", "-e:1: sweep: friction is a choice, not a number: it cannot be swept"),
    ("characteristic to char.txt", "-e:1: characteristic: to 'char.txt': unknown extension '.txt'; accepted .csv and .json"),
    ("characteristic paper exact", "-e:1: characteristic: give paper or exact once, not both"),
    ("equilibria to", "-e:1: equilibria: missing file name after 'to' (FILE.csv or FILE.json)"),
    ("limitcycle from run", "-e:1: limitcycle: no run yet: use run T first (e.g. run 10)"),
    ("limitcycle settle 5", "-e:1: limitcycle: settle is no longer an option: limitcycle computes the orbit by shooting, from the last run's end state (or `from start`); usage: limitcycle [LABEL] [until TMAX] [from run|start] [section stick|level] [wheel N|NAME] [level Z] [tol TOL] [as NAME] [to FILE.csv|FILE.json]"),
    ("limitcycle section edge", "-e:1: limitcycle: section 'edge': accepted stick or level"),
    ("limitcycle tol 0.5", "-e:1: limitcycle: tol TOL = 0.5: expected 0 < TOL < 0.1"),
    ("limitcycle until 0", "-e:1: limitcycle: until TMAX = 0 s: expected TMAX > 0 s"),
    ("fatigue", "-e:1: fatigue: no run yet: use run T first (e.g. run 10)"),
    ("fatigue w1", "-e:1: fatigue: w1 is in rad/s, not a torque: fatigue counts a torque in Nm (Mshaft, Mcoupling, Mt1, Mt2, Mm)"),
    ("fatigue Mshft", "-e:1: fatigue: unknown series 'Mshft': did you mean Mshaft? (show series lists them)"),
    ("run 1; fatigue cycle", "-e:1: fatigue: no limit cycle for the current parameters: use limitcycle first"),
    ("run 1; fatigue from 0 to 3", "-e:1: fatigue: T1 = 3 s is beyond the end of the last run (1 s)"),
]
for cmds, want in CASES:
    rc, out, err = ev(cmds)
    eq((rc, first_line(err)), (1, want), f"error for {cmds!r}")
# a failed command leaves the state as it was: the last sweep / parameters stay
rc, out, err = ev("characteristic setmotor to x.txt; show M0")
check(rc == 1 and not os.path.exists("x.txt"), "bad 'to' refused before anything is done")
rc, out, err = ev("characteristic setmotor to x.txt; show M0", "--keep-going")
check("M0 = 15300 Nm" in out, f"setmotor with a bad file name leaves M0: {out!r}")
rc, out, err = ev("run 2; fatigue k -1; fatigue bins 3", "--keep-going")
check("k K = -1: expected K > 0" in err and "over the whole last run" in out,
      "a bad fatigue option, then a good one")
# save can recompute what was computed
sv = os.path.join(TMP, "s.ss")
rc, out, err = ev(f"characteristic; equilibria; run 3; limitcycle; fatigue; sweep M0 15000 16000 2; save {sv}")
with open(sv) as f:
    text = f.read()
for c in ["characteristic", "equilibria", "run 3", "limitcycle", "fatigue",
          "sweep M0 15000 16000 2"]:
    check(re.search(r"^" + c + "$", text, re.M) is not None, f"save writes {c}: {text}")
# one run, and the cycle and the count on it (the memo wrote run 3 three times)
check("\nrun 3\nlimitcycle\nfatigue\n" in text and text.count("run 3") == 1,
      f"save writes the run once: {text}")
rc, out, err = ev(f"load {sv}")
eq((rc, err), (0, ""), "the saved session replays")
# limitcycle and fatigue analyse the last run: a later run must not break the replay
rc, out, err = ev(f"run 3; limitcycle; fatigue; set M0 17000; run 2; save {sv}")
rc, out2, err = ev(f"load {sv}; show M0")
eq((rc, err), (0, ""), "a session with a later run replays")
p1 = re.search(r"period\s+(\S+) s", out)
p2 = re.search(r"period\s+(\S+) s", out2)
check(p1 and p2 and p1.group(1) == p2.group(1) and "Limit cycle M0=15300" in out2,
      "the replay analyses the run the cycle came from")
d1 = re.search(r"= (\S+) per second", out)
d2 = re.search(r"= (\S+) per second", out2)
check(d1 and d2 and d1.group(1) == d2.group(1), "and counts the same damage")
check("M0 = 17000 Nm" in out2, "and ends with the later parameters")

# ---- at a terminal: progress on stderr, updated in place; Ctrl-C keeps what was done
import pty
import select
import time
from sslib import EXE


def pty_session(lines_and_waits, timeout=30):
    env = dict(os.environ, XDG_STATE_HOME=tempfile.mkdtemp(), TERM="xterm", INPUTRC="/dev/null",
               COLUMNS="200", LINES="50")
    pid, fd = pty.fork()
    if pid == 0:
        os.execve(EXE, [EXE], env)
    buf = b""

    def until(pattern, t, start=0):
        nonlocal buf
        end = time.time() + t
        while time.time() < end and not re.search(pattern, buf[start:]):
            r, _, _ = select.select([fd], [], [], 0.05)
            if r:
                try:
                    data = os.read(fd, 65536)
                except OSError:
                    break
                if not data:
                    break
                buf += data
        return re.search(pattern, buf[start:]) is not None

    got = []
    until(rb"stickslip> ", timeout)
    for send, pattern in lines_and_waits:
        mark = len(buf)
        os.write(fd, send)
        got.append(until(pattern, timeout, mark))
    os.write(fd, b"quit\r")
    until(rb"\x00", 2)
    os.waitpid(pid, 0)
    return buf.decode("utf-8", "replace"), got


pj = os.path.join(TMP, "partial.json")
text, got = pty_session([(b"sweep M0 14000 17000 40 transient 5 threads 1 to " + pj.encode() + b"\r",
                          rb"sweep M0: [1-9]\d* of 40 points"),
                         (b"\x03", rb"stickslip> "),
                         (b"show M0\r", rb"stickslip> ")])
check(all(got), f"pty: progress, Ctrl-C, prompt again: {got} {text[-400:]!r}")
check(re.search(r"\rsweep M0: \d+ of 40 points \(\d+%\)", text) is not None,
      "pty: a one-line progress indicator updated with \\r")
check(re.search(r"PARTIAL: [1-9]\d* of 40 points", text) and "interrupted:" in text and
      "marked partial" in text,
      f"pty: Ctrl-C stops the sweep and keeps the points done: {text[-600:]!r}")
check("M0 = 15300 Nm" in text, "pty: the session goes on")
try:
    with open(pj) as f:
        J = json.load(f)
except (OSError, ValueError) as e:
    J = None
    check(False, f"pty: the partial sweep's JSON: {e}")
if J:
    ndone = sum(1 for p in J["points"] if p["done"])
    check(J["partial"] is True and 0 < ndone < 40 and ndone == J["done"],
          f"pty: the JSON is marked partial with the points done ({ndone})")
    eq([p["x1"] for p in J["points"]][:2], [14000, 14000 + 3000 / 39], "pty: every point has its grid value")
    check(all(p["verdict"] == "not computed" for p in J["points"] if not p["done"]),
          "pty: the others are marked not computed")

# Issue 11 item 1: a fold of steady states is no loss of stability.  At Km
# -2000 a pair of unstable states appears at M0 = 9154.5 while the ascending
# state stays stable: the sweep reports the fold with the pair, no boundary,
# and every point is stable (the note names the stable state when the tracked
# one is not); the map marks a cell stable when any state there is.
rc, out, err = ev("set Km -2000; sweep M0 8000 10000 9")
eq(rc, 0, "fold sweep: status")
check("Stability boundary" not in out, f"a fold reported as a stability boundary:\n{out}")
# prose is filled to 80 columns: matched with the lines joined
m = re.search(r"Fold of steady states: M0 = (\S+) Nm .*?: 1 -> 3 states as M0 increases "
              r"the pair that appears: forward descending, s = (\S+) m/s, unstable; "
              r"forward descending, s = (\S+) m/s, unstable", " ".join(out.split()))
check(m is not None, f"the fold and its pair are printed:\n{out}")
if m:
    near(float(m.group(1)), 9154.515, 1e-3, "the fold")
    near(float(m.group(2)), 0.3445, 1e-3, "the pair's slip")
rows = [l.split() for l in out.splitlines() if re.match(r"^\s+\d+\.0\s+[13]\s", l)]
eq(len(rows), 9, "nine rows")
check(all(r[7] == "stable" for r in rows), f"every point has a stable state: {[r[7] for r in rows]}")
check(all(("stable: state 1 (ascending" in l) == (l.split()[1] == "3") for l in out.splitlines()
          if re.match(r"^\s+\d+\.0\s+[13]\s", l)),
      f"the note names the stable state where the tracked one is unstable:\n{out}")
rc, out, err = ev("sweep M0 9000 9500 3 Km -2000 -2000.5 2")
maprows = [l.split()[-1] for l in out.splitlines() if l.strip().startswith("-2000")]
eq(maprows, ["SSS", "SSS"], "the map marks cells with a stable state S")
# At Km -5000 the low-slip state loses stability at the Hopf point 14481.15 Nm
# between the two folds (13459.96 and 14636.6), though it is not the tracked one.
rc, out, err = ev("set Km -5000; sweep M0 12000 16000 9")
folds = [float(x) for x in re.findall(r"Fold of steady states: M0 = (\S+) Nm", out)]
eq(len(folds), 2, "Km -5000: two folds")
if folds:
    near(folds[0], 13459.96, 0.01, "Km -5000: the fold")
m = re.findall(r"Stability boundary: M0 = (\S+) Nm \([^)]*\) state 1 \(forward descending, "
               r"s = \S+ m/s\) loses stability", " ".join(out.split()))
eq(len(m), 1, "Km -5000: one boundary, of state 1")
if m:
    near(float(m[0]), 14481.15, 0.01, "Km -5000: the Hopf point")

# Issue 11 item 5: a sweep whose transients cannot run fails up front (as run
# does), one whose every point failed fails after it, and a script stops
# there; the messages in the file are whole.
rc, out, err = ev("sweep M0 14000 15000 3 transient 1e6; echo went-on")
eq(rc, 1, "transient 1e6: exit status")
check("went-on" not in out, f"the script went on after the failed sweep: {out!r}")
check("the transient of 1e+06 s cannot run at M0 = 14000: a run to 1e+06 s with dt = 0.001 s needs "
      "1000000001 output points; the limit is maxpoints = 2000000" in err, f"up-front check: {err!r}")
work = tempfile.mkdtemp()
rc, out, err = ev("set friction regularised eps 1e-12; sweep M0 15300 15400 2 transient 1 to f.csv; "
                  "echo went-on", cwd=work)
eq(rc, 1, "every transient failed: exit status")
check("went-on" not in out, f"the script went on: {out!r}")
check("sweep: every one of the 2 points failed (the first: transient: CVODE failed at t = " in err,
      f"all failed: {err!r}")
with open(os.path.join(work, "f.csv")) as fh:
    msgs = [r["message"] for r in csv.DictReader(fh)]
eq(len(msgs), 2, "two rows in the file")
check(all(m.startswith("transient: CVODE failed at t = ") and m.endswith("|h| = hmin.)") and
          len(m) > 160 for m in msgs), f"whole messages in the file: {msgs!r}")
check(all(f"1 point failed: {m}" in out for m in msgs), "each message printed whole once")

done("test_analysis")
