"""The commands of the paper's drive on a drive description (drive load):
reset restores the values the description was loaded with (from its own
file, aliases target by target) and the solver's defaults; friction gives
each contact's law, static bound (r Q mu_s of a Coulomb contact, by hand) and
maximum (Polach's wet and dry laws written out here); stats is the last
description run's; characteristic is the paper drive's own for paper.drive
and n m_R / N, n k0 / N^2 by hand for a drive with another gear ratio and
wheel radius; merge works whatever drive is loaded (the same bytes);
limitcycle ... to FILE writes the description's cycle (paper.drive: the
table's period and extremes); plot friction, characteristic and multipliers
draw the description's laws, constructions and last cycle."""
import json
import math
import os
import re
import tempfile

from sslib import check, done, eq, ev, run

TMP = tempfile.mkdtemp()
DRIVES = os.path.join("..", "..", "share", "drives")
PAPER_DRIVE = os.path.join(DRIVES, "paper.drive")


def path(name):
    return os.path.join(TMP, name)


def value(out, name):
    """The number of `show NAME`'s first line: NAME = VALUE UNIT."""
    m = re.search(r"^" + re.escape(name) + r" = (\S+)", out, re.M)
    return float(m.group(1)) if m else None


def flat(text):
    return " ".join(text.split())


# ---- reset ------------------------------------------------------------------------
# a description of its own file: the values it was loaded with, not the shipped ones
src = open(PAPER_DRIVE).read()
mine = src.replace("c = 0 Nms/rad\n# the rotor", "c = 123 Nms/rad\n# the rotor", 1)
check(mine != src, "the test's copy of paper.drive has axle.c = 123")
with open(path("mine.drive"), "w") as f:
    f.write(mine)
st, out, err = run("-e", f"drive load {path('mine.drive')}; set axle.c 550 M0 16000; "
                  "set rtol 1e-9; reset; show axle.c M0 rtol")
eq((st, err), (0, ""), "reset on a description: status")
eq((value(out, "axle.c"), value(out, "M0"), value(out, "rtol")), (123.0, 15300.0, 1e-8),
   f"reset: axle.c as loaded from the file (123), M0 15300, rtol the default:\n{out}")
check("restored axle.c = 550" not in out and "restored axle.c = 123" in flat(out),
      f"reset says what it restored:\n{out}")
# reset NAME: an alias target by target, the others kept
st, out, err = ev("drive load paper-damped; set axle.c 100 Q 90000; set wheel1c.load 70000; "
                  "reset Q; show axle.c wheel1c.load wheel2c.load")
eq((st, err), (0, ""), "reset Q: status")
eq((value(out, "axle.c"), value(out, "wheel1c.load"), value(out, "wheel2c.load")),
   (100.0, 82000.0, 82000.0), f"reset Q restores both loads, axle.c stays 100:\n{out}")
st, out, err = ev("drive load paper-damped; set axle.c 100; reset nope")
check(st != 0 and "'nope' is not a parameter of drive paper-damped" in err,
      f"reset of an unknown name refused by name: {err}")

# ---- friction -----------------------------------------------------------------------
st, out, err = ev(f"drive load oscillator; friction to {path('osc.csv')}")
eq((st, err), (0, ""), "friction on the oscillator: status")
# Coulomb's static bound r Q mu_s, by hand from oscillator.drive's numbers
r, load, mu_s = 0.5, 10000.0, 0.3
check(f"static bound r Q tau(0+) = {r * load * mu_s:.1f} Nm" in out,
      f"the oscillator's bound r Q mu_s = {r * load * mu_s} Nm:\n{out}")
rows = [ln.split(",") for ln in open(path("osc.csv")).read().splitlines()]
eq(rows[0], ["contact", "quantity", "value", "unit"], "friction CSV header")
got = {q: v for c, q, v, u in rows[1:]}
eq((got["law"], got["mu_s"], got["mu_k"], float(got["static_bound"])), ("coulomb", "0.3", "0.2", 1500.0),
   f"the oscillator's CSV: {rows}")


def polach(s, mu0, A, B, kA, kS, C=2.06e13, a=0.006, b=0.006, Q=82000.0, v=2.0):
    """Polach (Wear 258, 2005), eqs 11-13, the creepage s / v."""
    mu = mu0 * ((1 - A) * math.exp(-B * s) + A)
    eps = 2.0 / 3.0 * C * math.pi * a * a * b / (Q * mu) * (s / v)
    return 2 * mu / math.pi * (kA * eps / (1 + (kA * eps) ** 2) + math.atan(kS * eps))


def maximum(f, lo, hi):
    g = (math.sqrt(5) - 1) / 2
    for _ in range(200):
        x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
        if f(x1) > f(x2):
            hi = x2
        else:
            lo = x1
    return (lo + hi) / 2


st, out, err = ev(f"drive load split-adhesion; friction to {path('split.json')}")
eq((st, err), (0, ""), "friction on split-adhesion: status")
J = json.load(open(path("split.json")))
eq([c["name"] for c in J["contacts"]], ["wheel1c", "wheel2c"], "both contacts in the JSON")
for c, (mu0, A, B, kA, kS) in zip(J["contacts"], [(0.3, 0.4, 0.2, 0.3, 0.1), (0.55, 0.4, 0.6, 1, 0.4)]):
    f = lambda s: polach(s, mu0, A, B, kA, kS)
    sM = maximum(f, 1e-6, 5)
    check(abs(c["s_M"] - sM) < 1e-6 and abs(c["tau_M"] - f(sM)) < 1e-9,
          f"{c['name']}: the maximum of Polach's law written out here, {f(sM):.9f} at {sM:.7f} "
          f"m/s: {c['tau_M']} at {c['s_M']}")
    check(abs(c["m_M"] - 0.625 * 82000 * c["tau_M"]) < 1e-6 and c["mu0"] == mu0,
          f"{c['name']}: m_M = r Q tau_M and its mu0 {mu0}: {c}")
    check(f"maximum tau_M = {c['tau_M']:.6g} at s_M = {c['s_M']:.6g} m/s" in flat(out),
          f"{c['name']}'s maximum printed:\n{out}")
check(re.search(r"contact wheel1c on wheel1 .*law polach", flat(out)) and
      "mu0 = 0.55" in out and "no static bound" in out,
      f"each contact's law with its parameters; Polach has no static bound:\n{out}")
# paper.drive's contacts: the table's friction numbers
st, tab, err = ev("friction")
st, desc, err = ev(f"drive load {PAPER_DRIVE}; friction")
m = re.search(r"maximum tau_M = (\S+) at s_M = (\S+) m/s", flat(tab))
check(m and flat(desc).count(f"maximum tau_M = {m.group(1)} at s_M = {m.group(2)} m/s") == 2,
      f"paper.drive's two contacts have the table's maximum {m and m.groups()}:\n{desc}")

# ---- stats --------------------------------------------------------------------------
st, out, err = run("-e", "drive load paper-damped; run 0.5; events; stats")
eq((st, err), (0, ""), "stats on a description: status")
steps = re.search(r"integrator: (\d+) steps", out)
nev = re.search(r"^(\d+) events on drive paper-damped", out, re.M)
check(steps and re.search(r"^steps\s+" + steps.group(1) + "$", out, re.M),
      f"stats: the run's {steps and steps.group(1)} steps:\n{out}")
check(nev and re.search(r"^events logged\s+" + nev.group(1) + "$", out, re.M),
      f"stats: the {nev and nev.group(1)} events the run logged:\n{out}")
check(re.search(r"^end time reached \[s\]\s+0\.5$", out, re.M) and
      "the last run on drive paper-damped: 3 coordinates" in out, f"stats' end time:\n{out}")
st, out, err = ev("drive load paper-damped; stats")
check(st != 0 and "no run on drive paper-damped yet" in err, f"stats before a run: {err}")

# ---- characteristic ---------------------------------------------------------------


def char_rows(out):
    """quantity -> [value per contact] of a description's characteristic."""
    rows = {}
    for ln in out.splitlines():
        m = re.match(r"^  (\w+)\s+(?:Nm|rad/s|m/s|Nms/rad)?\s+((?:-?[\d.]+|-)(?:\s+(?:-?[\d.]+|-))*)$", ln)
        if m:
            rows[m.group(1)] = [None if x == "-" else float(x) for x in m.group(2).split()]
    return rows


st, tab, err = ev("characteristic exact")
st, desc, err = ev(f"drive load {PAPER_DRIVE}; characteristic to {path('ch.json')}")
eq((st, err), (0, ""), "characteristic on paper.drive: status")
T = {m.group(1): float(m.group(2)) for m in re.finditer(r"^  (\w+)\s+(-?[\d.]+)\s", tab, re.M)}
D = char_rows(desc)
for q in ["w_M", "m_M", "s_M", "w_I", "s_I", "slope", "intercept", "m_R", "k0", "M0", "Km"]:
    check(D.get(q) == [T[q], T[q]], f"paper.drive's {q} is the paper drive's {T.get(q)}: {D.get(q)}")
# by hand: the limiting line n m_R / N, n k0 / N^2 from the description's numbers
check(abs(T["M0"] - 2 * T["m_R"] / 3.65) < 0.1 and abs(T["Km"] - 2 * T["k0"] / 3.65 ** 2) < 0.1,
      f"M0 = 2 m_R / u, Km = 2 k0 / u^2 by hand: {T}")
J = json.load(open(path("ch.json")))
c0 = J["contacts"][0]
eq((c0["name"], c0["motor"], c0["N"], c0["n"]), ("wheel1c", "motor", 3.65, 2), "the JSON's motor data")
check(abs(c0["M0"] - 2 * c0["m_R"] / 3.65) < 1e-9 * abs(c0["M0"]), f"the JSON's M0 is 2 m_R / u: {c0}")
# another ratio and radius: N = 4 (the gear), w_R = v / r = 4 rad/s
other = src.replace("ratio = 3.65", "ratio = 4").replace("r = 0.625 m", "r = 0.5 m")
with open(path("other.drive"), "w") as f:
    f.write(other)
st, out, err = ev(f"drive load {path('other.drive')}; characteristic to {path('other.csv')}")
eq((st, err), (0, ""), "characteristic on a drive with u = 4, r = 0.5 m: status")
cells = {(c, q): float(v) for c, q, v, u in
         (ln.split(",") for ln in open(path("other.csv")).read().splitlines()[1:])}
mR, k0 = cells[("wheel1c", "m_R")], cells[("wheel1c", "k0")]
check(cells[("wheel1c", "w_R")] == 4.0 and cells[("wheel1c", "N")] == 4.0 and
      cells[("wheel1c", "rQ")] == 0.5 * 82000,
      f"w_R = v/r = 4 rad/s, N = 4, rQ = 41000 Nm: {cells}")
check(abs(cells[("wheel1c", "M0")] - 2 * mR / 4) < 1e-9 * abs(mR) and
      abs(cells[("wheel1c", "Km")] - 2 * k0 / 16) < 1e-9 * abs(k0),
      f"M0 = 2 m_R / 4, Km = 2 k0 / 16 by hand: {cells}")
check("the part's motor, motor, turns 4 times as fast as its wheel" in flat(out),
      f"characteristic says what N means:\n{out}")
st, out, err = ev("drive load oscillator; characteristic")
check(st == 0 and "rail: no construction: the friction curve has no maximum" in flat(out),
      f"the Coulomb contact has no construction, said so:\n{out}")
st, out, err = ev("drive load quill; characteristic setmotor")
check(st != 0 and "setmotor" in err and "MOTOR.M0" in err, f"setmotor refused by name: {err}")

# ---- merge, whatever drive is loaded --------------------------------------------------
SW = "sweep M0 14000 17000 5"
for k in (1, 2):
    st, out, err = ev(f"{SW} shard {k}/2 threads 1 to {path(f's{k}.json')}")
    eq((st, err), (0, ""), f"shard {k}/2")
st, out, err = ev(f"merge {path('s1.json')} {path('s2.json')} to {path('m0.csv')}")
eq((st, err), (0, ""), "merge: status")
st, out, err = ev(f"drive load paper-damped; merge {path('s1.json')} {path('s2.json')} to "
                  f"{path('m1.csv')}")
eq((st, err), (0, ""), "merge with a description loaded: status")
eq(open(path("m1.csv"), "rb").read(), open(path("m0.csv"), "rb").read(),
   "merge gives the same bytes with a description loaded")
check("Merged 2 shards" in out, f"merge says what it merged: {out}")

# ---- limitcycle ... to FILE -----------------------------------------------------------
st, tab, err = ev(f"set M0 15500; limitcycle from start to {path('t.json')}")
eq((st, err), (0, ""), "the table's limitcycle: status")
st, out, err = ev(f"drive load {PAPER_DRIVE}; set M0 15500; limitcycle to {path('d.json')}; "
                  f"limitcycle to {path('d.csv')}")
eq((st, err), (0, ""), "limitcycle ... to FILE on paper.drive: status")
TJ, DJ = json.load(open(path("t.json"))), json.load(open(path("d.json")))
check(abs(DJ["period"] - TJ["period"]) < 1e-6 * TJ["period"] and
      abs(DJ["period"] * DJ["freq"] - 1) < 1e-12,
      f"paper.drive's period is the table's: {DJ['period']} {TJ['period']}")
eq((DJ["drive"], DJ["contacts"], DJ["section_state"]["coordinates"]),
   ("paper", ["wheel1c", "wheel2c"], ["wheel1", "wheel2", "rotor"]), "the JSON names the drive")
check(len(DJ["section_state"]["th"]) == 3 and set(DJ["stick_frac"]) == {"wheel1c", "wheel2c"}
      and all(e["contact"] in DJ["contacts"] for e in DJ["events"]) and DJ["events"],
      f"the section state per coordinate, the events by contact: {DJ}")
check(abs(DJ["stick_frac"]["wheel1c"] - TJ["stick_frac1"]) < 1e-5,
      f"wheel 1's stuck share is the table's: {DJ['stick_frac']} {TJ['stick_frac1']}")
csv = [ln.split(",") for ln in open(path("d.csv")).read().splitlines()]
w1 = [r for r in csv if r[5] == "w.wheel1"]
tw1 = [s for s in TJ["series"] if s["name"] == "w1"][0]
check(w1 and abs(float(w1[0][8]) - tw1["max"]) < 1e-6, f"w.wheel1's max is w1's: {w1} {tw1}")

# ---- plots ------------------------------------------------------------------------------


def caption(out, fig):
    m = re.search(r"\. " + re.escape(fig) + r" \[\w+\]\n\s+(.*)", out)
    return m.group(1) if m else ""


st, out, err = ev(f"drive load split-adhesion; plot friction to {path('f.png')}; "
                  f"plot characteristic to {path('c.png')}; characteristic; plot list")
eq((st, err), (0, ""), "plot friction and characteristic on split-adhesion: status")
cap = caption(out, path("f.png"))
check("wheel1c: polach, mu0 = 0.3" in cap and "wheel2c: polach, mu0 = 0.55" in cap and
      "maximum 0.2711 at 0.4467 m/s" in cap and "maximum 0.4917 at 0.1656 m/s" in cap,
      f"the friction figure: a curve per law with its maximum: {cap}")
D = char_rows(out)
cap = caption(out, path("c.png"))
check(f"R on phidot = v/r ({D['m_R'][0]:.0f} Nm)" in cap and f"({D['m_R'][1]:.0f} Nm)" in cap and
      f"M0 = {D['M0'][0]:.0f} Nm" in cap, f"the construction per contact: {D} {cap}")
for f in ("f.png", "c.png"):
    check(open(path(f), "rb").read(8) == b"\x89PNG\r\n\x1a\n", f"{f} is a PNG")
st, out, err = ev(f"drive load bogie; plot friction to {path('b.png')}; plot list")
cap = caption(out, path("b.png"))
check(cap.count("maximum") == 1 and "ws1_c1, ws1_c2, ws2_c1, ws2_c2: paper" in cap,
      f"the bogie's four contacts share one law, one curve: {cap}")
st, out, err = ev(f"drive load paper-damped; plot multipliers to {path('m.png')}")
check(st != 0 and "no cycle on a description yet" in err, f"plot multipliers before a cycle: {err}")
st, out, err = ev(f"drive load paper-damped; set M0 15600; limitcycle; plot multipliers to "
                  f"{path('m.png')}; plot list")
eq((st, err), (0, ""), "plot multipliers on a description: status")
mu = re.search(r"free \|mu\| = (\S+):", out)
cap = caption(out, path("m.png"))
check(mu and f"the largest |mu| = {float(mu.group(1)):.6g}" in cap and
      "drive paper-damped, motor.M0 = 15600" in cap,
      f"the multipliers of the description's cycle, its drive named: {mu and mu.group(1)} {cap}")

# show series on a description: its own series, all or by name
st, out, err = ev("drive load quill; show series; show series quill.M w.rotor")
eq(st, 0, err)
check(re.search(r"^  quill\.M\s+Nm\s+torque of shaft quill$", out, re.M) and
      "\nquill.M [Nm]: torque of shaft quill\nw.rotor [rad/s]: rate of inertia rotor\n" in out
      and "Mshaft" not in out, f"show series lists quill's, not the paper's:\n{out}")
st, out, err = ev("drive load quill; show series w1")
check(st != 0 and "'w1' is not a series of drive quill" in err, f"a paper series refused: {err}")

done("cli_drive_cmds")
