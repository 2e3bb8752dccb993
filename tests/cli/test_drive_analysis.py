"""Steady states, branches and sweeps on a drive description through the
program: equilibria of share/drives/paper.drive (a description, not the
table) prints the paper's solver's states and eigenvalues; paper-damped's
Hopf point in M0 is the table's with c1 and cr set and the one of a 5 x 5
linearisation written out here (its eigenvalues by the characteristic
polynomial's roots); branch steady finds it and the stuck state's bound
2 r Q tau0 / u; sweep on a description gives the table's numbers for the
same drive; its shards merge into the unsharded sweep's files, byte for
byte, and shards of different drives are refused by name."""
import cmath
import csv
import math
import os
import re
import tempfile

from sslib import check, done, eq, ev

PAPER_DRIVE = os.path.join("..", "..", "share", "drives", "paper.drive")


def eig_tables(out):
    """The numbers of every eigenvalue row (Re Im f zeta), in order."""
    rows = []
    for line in out.splitlines():
        m = re.match(r"^\s+\d+\s+(-?\d+\.\d+)\s+(-?\d+\.\d+)\s+(\d+\.\d+)\s+(-?\d+\.\d+|-)$", line)
        if m:
            rows.append(m.groups())
    return rows


# ---- equilibria: the description of the paper's drive is the paper's ----------
for setting in ["", "set M0 8000 Km -1000; ", "set M0 1000 Km -1000; "]:
    st, table, err = ev(setting + "equilibria")
    eq(st, 0, f"{setting}equilibria (table) status: {err}")
    st, desc, err = ev(f"drive load {PAPER_DRIVE}; " + setting + "equilibria")
    eq(st, 0, f"{setting}equilibria (description) status: {err}")
    a, b = eig_tables(table), eig_tables(desc)
    check(a and a == b, f"{setting}: the description's eigenvalues are the table's:\n{a}\n{b}")
    n_table = len(re.findall(r"^State \d+ ", table, re.M))
    n_desc = len(re.findall(r"^State \d+ ", desc, re.M))
    check(n_table == n_desc and n_desc >= 1, f"{setting}: {n_desc} states against {n_table}")
    if setting.startswith("set M0 1000"):
        check(re.search(r"State 1 \(part 1, stuck\): stable; 2 contacts held, static margin "
                        r"3300\.0 Nm", " ".join(desc.split())),
              f"the stuck state with the paper's margin r Q tau0 - (u/2) M0 = 3300 Nm:\n{desc}")
        check(re.search(r"wheel1c\s+stuck\s+0\s+1825\.0", desc), f"each wheel (u/2) M0:\n{desc}")

# the bogie: its states with the modes of the contacts (M0 2000: both stuck,
# the rotors against each other undamped: a centre, not stable)
st, out, err = ev("drive load bogie; set M0 2000; equilibria")
eq(st, 0, f"bogie equilibria: {err}")
check(re.search(r"^\s+1\s+1, 2\s+0, 0\s+stuck\s+0\.0000\s+0\.0000\s+12\.513\s+centre$", out, re.M),
      f"bogie stuck, a centre at 12.513 Hz (sqrt(kr/Ir)/2pi = "
      f"{math.sqrt(3.4e5 / 55) / 2 / math.pi:.3f}):\n{out}")
st, out, err = ev("drive load bogie; equilibria")
slips = re.findall(r"^\s+\d+\s+1, 2\s+(\S+), (\S+)\s+forward", out, re.M)
check(len(slips) == 3 and ("0.0255394012", "0.0255394012") in slips,
      f"bogie: the wheelsets alike at the paper's slip and the mirrored pair:\n{out}")
# to FILE: a row per state, each contact's mode, slip and torque
with tempfile.TemporaryDirectory() as tmp:
    st, out, err = ev(f"drive load bogie; set M0 14000; equilibria to {tmp}/e.csv")
    rows_ = open(f"{tmp}/e.csv").read().splitlines()
    check(rows_ and rows_[0].startswith("state,part,other,slip [m/s],slip_other [m/s]") and
          "ws2_c2.mode,ws2_c2.s [m/s],ws2_c2.Mt [Nm]" in rows_[0], f"CSV header: {rows_[:1]}")
    alike = [r.split(",") for r in rows_[1:] if r.split(",")[10] == "stable"]
    check(len(rows_) == 6 and len(alike) == 1 and abs(float(alike[0][3]) - 0.0105116376) < 1e-9
          and abs(float(alike[0][4]) - float(alike[0][3])) < 1e-12 and alike[0][11] == "forward",
          f"bogie M0 14000: 5 states, the stable one with both wheelsets at the paper's slip: {rows_}")
# moving vehicle: refused by name
st, out, err = ev("drive load bogie; set vehicle.moving 1; equilibria")
check(st != 0 and ("constant speed" in err or "moving" in err), f"moving vehicle refused: {err}")


# ---- the Hopf point of paper-damped --------------------------------------------
def tau(s, d1=False):
    a, b, c, alpha, beta, tau0 = 1.14, 1e-5, 5.69, 0.212, 0.811, 0.1
    x, e = s - b, math.exp(-c * s ** beta)
    t = a * x ** alpha * e
    if d1:
        return t * (alpha / x - c * beta * s ** (beta - 1))
    return tau0 + t


def charpoly(A):
    """Coefficients of det(l I - A), highest first (Faddeev-LeVerrier)."""
    n = len(A)
    M = [[0.0] * n for _ in range(n)]
    c = [1.0]
    for k in range(1, n + 1):
        AM = [[sum(A[i][j] * M[j][l] for j in range(n)) for l in range(n)] for i in range(n)]
        M = [[AM[i][j] + (c[-1] if i == j else 0.0) for j in range(n)] for i in range(n)]
        AM = [[sum(A[i][j] * M[j][l] for j in range(n)) for l in range(n)] for i in range(n)]
        c.append(-sum(AM[i][i] for i in range(n)) / k)
    return c


def roots(c):
    """Durand-Kerner on the monic polynomial c."""
    n = len(c) - 1
    z = [(0.4 + 0.9j) ** k * 300 for k in range(n)]
    for _ in range(2000):
        nz = []
        for i in range(n):
            p = sum(c[k] * z[i] ** (n - k) for k in range(n + 1))
            q = 1
            for j in range(n):
                if j != i:
                    q *= z[i] - z[j]
            nz.append(z[i] - p / q)
        z = nz
    return z


def max_re(s, c1=325.0, cr=63.0):
    """The largest real part of the damped drive linearised at slip s:
    coordinates th2 - th1, thr - u th2, z1, z2, zr; friction slope d."""
    I, Ip, Ir, k1, kr, u, Km = 185.0, 210.0, 55.0, 7.63e6, 3.4e5, 3.65, -10000.0
    r, Q = 0.625, 82000.0
    d = r * r * Q * tau(s, True)
    A = [[0, 0, -1, 1, 0],
         [0, 0, 0, -u, 1],
         [k1 / I, 0, (-d - c1) / I, c1 / I, 0],
         [-k1 / Ip, u * kr / Ip, c1 / Ip, (-d - c1 - u * u * cr) / Ip, u * cr / Ip],
         [0, -kr / Ir, 0, u * cr / Ir, (Km - cr) / Ir]]
    return max(z.real for z in roots(charpoly(A)))


lo, hi = 0.0224, 0.03  # from just past the law's maximum, where the slope turns negative
for _ in range(60):
    m = 0.5 * (lo + hi)
    if max_re(m) < 0:
        lo = m
    else:
        hi = m
s_h = 0.5 * (lo + hi)
M0_ref = 2 * 0.625 * 82000 * tau(s_h) / 3.65 + 10000 * 3.65 * s_h / 0.625

st, out, err = ev("drive load paper-damped; branch hopf M0 c1 325 325 1 in 14000 16500")
eq(st, 0, f"branch hopf on paper-damped: {err}")
m = re.search(r"^\s+325\s+(\d+\.\d+)\s+Hopf\s+(\d+\.\d+)\s+1\s+(\S+)\s+loses stability$", out, re.M)
check(m, f"one Hopf point:\n{out}")
if m:
    x = float(m.group(1))
    check(abs(x - 15154.79) < 0.01, f"paper-damped's Hopf point {x} (doc/studies.md: 15154.79)")
    check(abs(x - M0_ref) < 1e-3, f"Hopf {x} against the written-out linearisation {M0_ref:.6f}")
    check(abs(float(m.group(3)) - s_h) < 1e-8, f"its slip {m.group(3)} against {s_h:.10f}")
# the table with c1 and cr set: branch steady's Hopf point
st, out2, err = ev("set c1 325 cr 63; branch steady M0 14000 16500")
mh = re.search(r"Hopf\D+?(\d{5}\.\d+)", " ".join(out2.split()))
check(mh and m and abs(float(mh.group(1)) - float(m.group(1))) < 1e-3,
      f"the table's Hopf point {mh and mh.group(1)} against the description's {m and m.group(1)}")
# several values of a second parameter: the Hopf point rises with the axle's damping
st, out, err = ev("drive load paper-damped; branch hopf M0 c1 0 2000 3 in 14000 16500 points 51")
xs = [float(v) for v in re.findall(r"^\s+\d+\s+(\d{5}\.\d+)\s+Hopf", out, re.M)]
check(len(xs) == 3 and xs[0] < xs[1] < xs[2], f"Hopf M0 rises with c1: {xs}\n{out}")
check(len(xs) == 3 and abs(xs[0] - 15145.95) < 0.01 and abs(xs[2] - 15208.4) < 30,
      f"c1 0 (cr 63): doc/studies.md's 15145.95: {xs}")

# branch steady: the Hopf point, the stuck state's bound 2 r Q tau0 / u
st, out, err = ev("drive load paper-damped; branch steady M0 1000 16500 points 32")
eq(st, 0, f"branch steady: {err}")
flat = " ".join(out.split())
mb = re.search(r"bound of the stuck state at M0 = (\S+) Nm: 1 stuck state below, 0 above", flat)
check(mb and abs(float(mb.group(1)) - 2 * 0.625 * 82000 * 0.1 / 3.65) < 1e-4,
      f"the stuck state's bound at 2 r Q tau0 / u = {2 * 0.625 * 82000 * 0.1 / 3.65:.6f}:\n{out}")
mh = re.search(r"Hopf point at M0 = (\S+) Nm, (\S+) Hz", flat)
check(mh and abs(float(mh.group(1)) - M0_ref) < 1e-3, f"branch steady's Hopf point:\n{out}")
# bad input: a parameter the drive does not have, named with the drive
st, out, err = ev("drive load paper-damped; branch steady k9 1 2")
check(st != 0 and "k9 is not a parameter of drive paper-damped" in err, f"unknown parameter: {err}")
# branch cycle on a description: from the limit cycle at 15300 up through the
# period doubling (stable below, unstable above), ending on its target
st, out, err = ev("drive load paper-damped; set M0 15300; branch cycle M0 15650; "
                  "branch pd M0 axle.c 0 900 points 5; show results")
eq(st, 0, f"branch cycle on paper-damped: {err}")
pd_out = out[out.index("The period doubling of drive"):]
out = out[:out.index("The period doubling of drive")]
check("Branch of cycles of drive paper-damped in M0 towards 15650 Nm" in out and
      "reached M0 = 15650" in out, f"branch cycle's head:\n{out}")
brows = re.findall(r"^\s+(1\d{4}(?:\.\d+)?)\s+(0\.\d{6})\s+\S+\s+\d+\s+(\S+)\s+(stable|unstable)\s+\d/\d$",
                   out, re.M)
check(len(brows) >= 5 and brows[0][3] == "stable" and brows[-1][3] == "unstable" and
      float(brows[-1][0]) == 15650, f"stable from 15300, unstable at 15650:\n{out}")
check(all((float(m) < 1) == (v == "stable") for _, _, m, v in brows),
      f"the verdict is |mu| < 1:\n{out}")
mpd = re.search(r"PD1\s+period doubling \(a multiplier at -1\) at M0 = (\S+): the cycle loses "
                r"stability", out)
check(mpd and 15550 < float(mpd.group(1)) < 15590, f"the period doubling located:\n{out}")
check("w.wheel1 [rad/s]" in out and "daxle.M [Nm]" in out, f"the description's columns:\n{out}")
# the period doubling continued in (M0, axle.c) from that branch (issue 28 on a description):
# a point of the curve is where a branch in M0 at its axle.c finds its PD (to the branch's
# printed digits), and the curve is the built-in drive's in (M0, c1) (the paper's table with
# the same dampers) to 0.01 Nm
check("The period doubling of drive paper-damped continued in (M0, axle.c) from the branch's "
      "PD at M0 = 15570.3" in pd_out, f"the curve's head:\n{pd_out}")
crv = [(float(c), float(m), float(mu)) for c, m, mu in re.findall(
    r"^\s+(\d+\.\d\d)\*?\s+(\d+\.\d{3})\s+0\.\d{6}\s+(-\S+)\+0\.00000i\s+3\.1416\s", pd_out, re.M)]
check(len(crv) == 5 and all(abs(mu + 1) < 1e-3 for _, _, mu in crv) and
      all(b[0] > a[0] and b[1] > a[1] for a, b in zip(crv, crv[1:])) and
      any(c == 325.0 and abs(m - float(mpd.group(1))) < 0.05 for c, m, _ in crv),
      f"5 points with a multiplier at -1, M0 rising with axle.c, through the branch's PD:\n{pd_out}")
check(re.search(r"NAME\s+drive curve\s+PD curve of drive paper-damped in \(M0, axle.c\)"
                .replace("NAME", "PD"), out + pd_out) and
      re.search(r"drive branch\s+branch of cycles of drive paper-damped in M0", pd_out),
      f"the branch and the curve kept (show results):\n{pd_out}")
c_hi, m_hi, _ = crv[-2]
st, out2, err = ev(f"drive load paper-damped; set axle.c {c_hi}; set M0 15560; branch cycle M0 15600")
m2 = re.search(r"PD1\s+period doubling \(a multiplier at -1\) at M0 = (\S+):", out2)
check(st == 0 and m2 and abs(float(m2.group(1)) - m_hi) <= 0.05,
      f"at axle.c = {c_hi} the branch in M0 has its PD at the curve's M0 = {m_hi}:\n{out2}{err}")
st, out3, err = ev("set c1 325; set cr 63; set M0 15560; limitcycle; branch cycle M0 15600; "
                   "branch pd M0 c1 0 900 points 3")
ref = [(float(c), float(m)) for c, m in re.findall(r"^\s+(\d+\.\d\d)\*?\s+(\d+\.\d{3})\s+0\.\d{6}\s",
                                                   out3, re.M)]
def ref_at(c):
    a, b = min(zip(ref, ref[1:]), key=lambda ab: abs(ab[0][0] + ab[1][0] - 2 * c))
    return a[1] + (c - a[0]) * (b[1] - a[1]) / (b[0] - a[0])
check(st == 0 and len(ref) == 3 and all(abs(m - ref_at(c)) < 0.01 for c, m, _ in crv[1:4]),
      f"the built-in drive's PD curve in (M0, c1): {ref} vs the description's {crv}:\n{err}")
# the changes of the event sequence named on the description's branch as on the built-in
# drive's: GS1 (stable on both sides) and GS2 (unstable) grazing-sliding, each from cycles shot
# on both sides; GS2 where the built-in drive's branch (15560 .. 15600) brackets it
gs = {m.group(1): (float(m.group(2)), float(m.group(3)), m.group(4)) for m in re.finditer(
    r"^  (GS\d)\s+the event sequence changes near M0 = \S+: .*\n\s+grazing-sliding at M0 = "
    r"(\S+) \.\. (\S+): wheel 2's slip touches zero inside the stick band: .*?, "
    r"(stable|unstable) on both sides$", out, re.M)}
check(set(gs) == {"GS1", "GS2"} and gs["GS1"][2] == "stable" and gs["GS2"][2] == "unstable" and
      all(0 <= hi - lo < 1e-2 for lo, hi, _ in gs.values()) and 15480 < gs["GS1"][0] < 15495 and
      15580 < gs["GS2"][0] < 15590, f"GS1 and GS2 named on the description:\n{out}")
mref = re.search(r"^  GS1\s+.*\n\s+grazing-sliding at M0 = (\S+) \.\. (\S+): wheel 2's", out3, re.M)
check(mref and "GS2" in gs and abs(float(mref.group(1)) - gs["GS2"][0]) < 0.05,
      f"the built-in drive's grazing-sliding at {mref and mref.group(1)}, the description's at "
      f"{gs.get('GS2')}:\n{out3}")
# bad input on a description
for cmd, want in [
        ("branch cycle k9 1", "k9 is not a parameter of drive paper-damped"),
        ("branch cycle M0", "missing TO; usage: branch cycle PARAM [FROM] TO"),
        ("branch cycle M0 16000 from foo", "from: on a description accepted from hopf"),
        ("branch cycle M0 16000 sideways", "unexpected 'sideways': on a description accepted"),
        ("branch cycle M0 15300 16000 from hopf", "FROM and from hopf: give one start"),
        ("set M0 15300; branch cycle M0 15300", "expected a value other than the start's 15300"),
        ("set M0 14000; branch cycle M0 15000", "no start cycle on drive paper-damped at M0 = 14000"),
        ("branch onset M0 M0 0 1 2", "M0 twice: PARAM2 must differ from PARAM1"),
        ("branch onset M0 axle.c 0 1 2 margin 3", "margin 3: expected 0 < F <= 1"),
        ("branch onset M0 axle.c 0 1 2 curves", "curves: on a description the onset table is the scan"),
        ("branch cycle M0 16000 switch PD1", "switch: on a description branch switching at PD or BP is the paper's drive's so far"),
        ("branch ns M0 axle.c 0 900", "no branch of cycles: branch cycle M0 ... on drive paper-damped first"),
        ("branch ns M0 M0 0 900", "M0 twice: PARAM2 must differ from PARAM1"),
        ("branch pd M0 k9 0 900", "k9 is not a parameter of drive paper-damped")]:
    st, out, err = ev("drive load paper-damped; " + cmd)
    check(st != 0 and want in err, f"{cmd}: {err}")

# ---- sweeps on a description -----------------------------------------------------
def rows(out):
    return re.findall(r"^\s+(\d+\.\d)\s+(\d+)\s+(\d+)\s+(\w+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\w+)", out, re.M)


st, t_out, err = ev("set c1 325 cr 63; sweep M0 14000 16500 6")
st2, d_out, err2 = ev("drive load paper-damped; sweep M0 14000 16500 6")
eq(st2, 0, f"sweep on paper-damped: {err2}")
check(rows(t_out) and rows(t_out) == rows(d_out),
      f"the description's sweep is the table's:\n{t_out}\n{d_out}")
check(d_out.startswith("Drive paper-damped: Sweep of M0"), f"the title names the drive:\n{d_out}")
# a map over an element parameter: stable at 15150 Nm only with the axle damped
st, out, err = ev("drive load paper-damped; sweep axle.c 0 2000 3 M0 15000 15300 3")
check(re.search(r"15150\.0 Nm\s+USS$", out, re.M), f"the map over axle.c and M0:\n{out}")
# the transient's columns: the description's series
with tempfile.TemporaryDirectory() as tmp:
    p = os.path.join(tmp, "t.csv")
    st, out, err = ev(f"drive load paper-damped; sweep M0 15000 15500 2 transient 1 series "
                      f"w.wheel1 axle.M to {p}")
    eq(st, 0, f"transient sweep: {err}")
    lines = open(p).read().splitlines()
    check(lines and "w.wheel1_min [rad/s],w.wheel1_max [rad/s],axle.M_min [Nm]" in lines[0],
          f"CSV columns of the description's series: {lines[:1]}")
    f0 = lines[1].split(",")
    w = 2 / 0.625 + float(f0[7]) / 0.625  # the steady state's wheel rate, v/r + s/r
    check(abs(float(f0[11]) - w) < 1e-6 and abs(float(f0[12]) - w) < 1e-6,
          f"at 15000 Nm the run rests at the stable state's w = {w}: {f0[11:13]}")
    f1 = lines[2].split(",")
    check(float(f1[11]) == 2 / 0.625 and float(f1[12]) > 4 and float(f1[15]) > 0.1,
          f"at 15500 Nm stick-slip: w.wheel1 from v/r up, wheel 1 stuck part of the time: {f1}")

    # the stick-slip cycle's period: the table's cycle analysis of the same drive
    per = []
    for pre in ("drive load paper-damped; ", "set c1 325 cr 63; "):
        st, out, err = ev(pre + "sweep M0 15500 15500 1 transient 4 settle 2")
        m = re.search(r"^\s+15500\.0\s.*\s(0\.\d+)$", out, re.M)
        per.append(float(m.group(1)) if m else None)
    check(per[0] and per[1] and abs(per[0] - per[1]) <= 2e-5 * per[1],
          f"the description's period (stick entries) is the table's (cycle analysis): {per}")

    # shards and merge: the whole grid's files byte for byte; other drives refused
    cmd = "sweep M0 14000 16500 5 axle.c 0 1000 2"
    st, out, err = ev(f"drive load bogie; {cmd.replace('axle.c', 'ws1_axle.c')} to {tmp}/whole.json; "
                      f"{cmd.replace('axle.c', 'ws1_axle.c')} to {tmp}/whole.csv; "
                      + "; ".join(f"{cmd.replace('axle.c', 'ws1_axle.c')} shard {k}/3 to {tmp}/b-{k}.json"
                                  for k in (1, 2, 3)))
    eq(st, 0, f"bogie shards: {err}")
    st, out, err = ev(f"merge {tmp}/b-1.json {tmp}/b-2.json {tmp}/b-3.json to {tmp}/m.json; "
                      f"merge {tmp}/b-1.json {tmp}/b-2.json {tmp}/b-3.json to {tmp}/m.csv")
    eq(st, 0, f"merge: {err}")
    check(open(f"{tmp}/m.json").read() == open(f"{tmp}/whole.json").read(),
          "merged JSON is the unsharded sweep's")
    check(open(f"{tmp}/m.csv").read() == open(f"{tmp}/whole.csv").read(),
          "merged CSV is the unsharded sweep's")
    check('"drive": {"name": "bogie", "text": "drive bogie' in open(f"{tmp}/whole.json").read(),
          "the sweep's JSON records its drive")
    # the same command on another drive, or on the table, is refused by name
    cmd = "sweep M0 14000 16500 6"
    st, out, err = ev(f"drive load bogie; {cmd} shard 1/2 to {tmp}/o-1.json; drive load "
                      f"paper-damped; {cmd} shard 2/2 to {tmp}/d-2.json; drive load paper; {cmd} "
                      f"shard 2/2 to {tmp}/p-2.json")
    eq(st, 0, f"other shards: {err}")
    st, out, err = ev(f"merge {tmp}/o-1.json {tmp}/d-2.json")
    check(st != 0 and "is a sweep of drive paper-damped" in err and "of drive bogie" in err and
          "shards of different drives are not merged" in err, f"different drives refused: {err}")
    st, out, err = ev(f"merge {tmp}/o-1.json {tmp}/p-2.json")
    check(st != 0 and "the paper's drive (the parameter table)" in err, f"table shard refused: {err}")
    # the same drive with one element changed: refused too
    st, out, err = ev(f"drive load bogie; set ws2_axle.c 100; {cmd} shard 2/2 to {tmp}/c-2.json")
    st, out, err = ev(f"merge {tmp}/o-1.json {tmp}/c-2.json")
    check(st != 0 and "its elements or parameters differ" in err, f"changed drive refused: {err}")

# what does not work on a description yet says so by name
# sweep ... follow on a description: rolling below the Hopf point, the
# stick-slip cycle above it (the period limitcycle gives there), and down
# again from the cycle at 15400 to the cycle at 15300
st, out, err = ev("drive load paper-damped; sweep M0 15100 15400 2 follow both transient 2")
eq(st, 0, f"sweep follow on paper-damped: {err}")
frows = re.findall(r"^  (up|down)\s+(\d+)\s+(steady|cycle|irregular|unsettled|failed)\s+(\S+)", out, re.M)
check(frows[:2] == [("up", "15100", "steady", "-"), ("up", "15400", "cycle", frows[1][3])]
      and len(frows) == 4 and frows[2][:3] == ("down", "15400", "cycle"),
      f"follow's rows:\n{out}")
st, lc, err = ev("drive load paper-damped; set M0 15400; limitcycle")
mt = re.search(r"^  period\s+(\S+) s", lc, re.M)
check(mt and len(frows) > 1 and abs(float(frows[1][3]) - float(mt.group(1))) < 1e-5,
      f"the followed cycle's period {frows[1][3] if len(frows) > 1 else None} against "
      f"limitcycle's {mt.group(1) if mt else None}")
check("w.wheel1 [rad/s]" in out and "up: steady at M0 = 15100, cycle" in out,
      f"the description's column and the jump:\n{out}")
st, out, err = ev("drive load paper-damped; sweep M0 15000 15100 2 follow up to f.csv")
check(st != 0 and "first and to FILE are the paper's drive's so far" in err, f"to FILE: {err}")
# an orbit diagram on the description: the maxima of w.wheel1 on the dense
# output are the paper's drive's with the same dampers (the stick-slip cycle
# at 15300 has two maxima, 3.23287 and 4.09276) to 1e-7; plot sweep draws it
OD = "sweep M0 15300 15400 2 transient 2 peaks {} returns 6 to {}"
tmp = tempfile.mkdtemp()
st, out, err = ev(f"drive load paper-damped; {OD.format('w.wheel1', tmp + '/pd.csv')}; plot "
                  f"sweep to {tmp}/pd.png; sweep M0 15300 15400 2 transient 1 series w.wheel2; "
                  f"plot sweep to {tmp}/pd2.png series w.wheel2; sweep M0 15100 15200 2 axle.c 0 "
                  f"500 2; plot map to {tmp}/map.png; report {tmp}/r; drive load paper; save "
                  f"{tmp}/s.ss")
eq(st, 0, f"peaks on paper-damped: {err}")
md = open(f"{tmp}/r.md").read()
caps = re.findall(r"^\*Figure \d\.\* (.*)$", md, re.M)
check(len(caps) == 3 and caps[0].startswith("Sweep of drive paper-damped's M0 from 15300 to 15400 "
      "Nm (2 points): as points, the maxima of w.wheel1") and caps[2].startswith(
      "Stability map over M0 = 15100..15200 Nm (2 points) and axle.c = 0..500 Nms/rad") and
      all("drive paper-damped (its other parameters as set)" in c and "M0 = 15300" not in c
          for c in caps), f"the figures' captions name the drive, not the table's values:\n{caps}")
check(os.path.getsize(f"{tmp}/map.png") > 10000, "plot map draws a description's map")
sv = open(f"{tmp}/s.ss").read()
check("sweep" not in sv and "plot" not in sv,
      f"save on the paper's drive replays no sweep or figure of a description:\n{sv}")
check("w.wheel1 peaks" in out and re.search(r"^\s+15300\.0 .* 2/6\s*$", out, re.M),
      f"the peaks' column: two distinct maxima of six at 15300:\n{out}")
st, out2, err = ev(f"set c1 325 cr 63; {OD.format('w1', tmp + '/pp.csv')}")
eq(st, 0, err)
def peaks_of(f):
    rows = [r for r in csv.reader(open(f)) if r and not r[0].startswith("#")]
    h = rows[0]
    return [[float(r[j]) for j in range(len(h)) if "_peak" in h[j]] for r in rows[1:]]
pd, pp = peaks_of(f"{tmp}/pd.csv"), peaks_of(f"{tmp}/pp.csv")
check(len(pd) == 2 and len(pd[0]) == 6 and all(abs(a - b) < 1e-7 * b for x, y in zip(pd, pp)
                                               for a, b in zip(x, y)),
      f"the description's maxima are the paper's drive's:\n{pd}\n{pp}")
check(abs(max(pd[0]) - 4.0927551) < 2e-7 and abs(min(pd[0]) - 3.2328740) < 2e-7,
      f"the cycle's two maxima at 15300: {pd[0]}")
check(os.path.getsize(f"{tmp}/pd.png") > 10000 and os.path.getsize(f"{tmp}/pd2.png") > 10000,
      "plot sweep draws a description's sweeps")
st, out, err = ev("drive load paper-damped; sweep M0 15000 15100 2 peaks w1")
check(st != 0 and "peaks w1: not a series of the state of drive paper-damped" in err and
      "axle.twist" in err, f"a paper series refused with the drive's: {err}")
st, out, err = ev("drive load paper-damped; sweep k9 1 2 2")
check(st != 0 and "k9 is not a parameter of drive paper-damped" in err, f"unknown parameter: {err}")
st, out, err = ev("drive load paper-damped; sweep M0 1 2 2 transient 1 series w1")
check(st != 0 and "w1 is not a series of drive paper-damped" in err, f"paper series refused: {err}")

done("drive_analysis")
