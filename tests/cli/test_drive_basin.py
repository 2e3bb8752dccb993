"""basin, control and fit on a loaded description (issue 24), as a user types
them: on paper-damped.drive at M0 = 15100 Nm the rolling state and the 39 Hz
stick-slip cycle coexist, and the basin over w.wheel1 and axle.twist finds
both, the steady state by equilibria's number, in the table, the CSV, the
JSON and plot basin; the paper's drive of the table with the same dampers
gives the same map; control compares the drive with and without the slip
controller with the table of the paper's drive; fit recovers the axle's
damping from a ring-down the program computed, with noise added; the
controller, unknown coordinates and the options not there yet refuse by
name."""
import csv
import json
import math
import os
import random
import re
import tempfile

from sslib import check, done, eq, ev

tmp = tempfile.mkdtemp()
grid = "basin w.wheel1 0 3.2 2 axle.twist 0 0.004 2 around steady transient 1"
png, js, cs = (os.path.join(tmp, f) for f in ("b.png", "b.json", "b.csv"))
st, out, err = ev(f"drive load paper-damped; set M0 15100; {grid} to {js}; plot basin to {png}; "
                  f"{grid} to {cs}")
eq(st, 0, f"basin on paper-damped: {err}")
check(re.search(r"^\s+0\s+steady .* 3 \(75%\)\s+#1$", out, re.M),
      f"the steady state #1 (equilibria's number) at 3 of 4 points:\n{out}")
m = re.search(r"^\s+1\s+cycle\s+(\S+)\s+3\.2000\.\.(\S+)\s+\d+\s+\S+\s+1 \(25%\)\s+"
              r"(\S+) Hz, sticks 1/1$", out, re.M)
check(m and abs(float(m.group(1)) - 0.025461) < 2e-6,
      f"the 39 Hz cycle by period, w.wheel1's range and each contact's sticks:\n{out}")
check(re.search(r"^\s+0\.004  00\n\s+0  10$", out, re.M),
      f"the map: w.wheel1 = 0 at zero twist stick-slips:\n{out}")
with open(js) as f:
    j = json.load(f)
eq(j["drive"], "paper-damped", "the JSON names the drive")
eq(j["coordinates"], ["w.wheel1", "axle.twist"], "the JSON's coordinates")
eq([c["steady"] for c in j["categories"]], [[1], []], "steady states by number")
eq(j["categories"][1]["sticks"], [1, 1], "sticks per contact")
with open(cs) as f:
    rows = list(csv.DictReader(f))
eq(len(rows), 4, "a CSV row per point")
eq([x["category"] for x in rows], ["1", "0", "0", "0"], "point (0, 0) on the cycle")
check("w.wheel1_min [rad/s]" in rows[0], f"columns named by the series: {list(rows[0])}")
check(os.path.getsize(png) > 10000, "plot basin writes the figure")

# the paper's drive of the table with the same dampers: the same map and period
st, out2, err = ev("set c1 325 cr 63 M0 15100; basin w1 0 3.2 2 twist 0 -0.004 2 around "
                   "steady transient 1")
eq(st, 0, err)
m2 = re.search(r"^\s+1\s+cycle\s+(\S+)\s", out2, re.M)
check(m and m2 and abs(float(m.group(1)) - float(m2.group(1))) < 1e-6,
      f"the paper's period {m2 and m2.group(1)}")
check(re.search(r"^\s+-0\.004  00\n\s+0  10$", out2, re.M), f"the paper's map (its twist "
      f"phi2 - phi1, the description's th1 - th2):\n{out2}")

# refused by name
st, out, err = ev("drive load paper-damped; set control slip; basin w.wheel1 3 4 2 w.wheel2 3 4 "
                  "2 transient 0.2")
check(st != 0 and "slip controller" in err, f"the controller refused by name: {err}")
st, out, err = ev("drive load paper-damped; basin w1 3 4 2 w.wheel2 3 4 2")
check(st != 0 and "unknown coordinate 'w1' of drive paper-damped" in err and "axle.twist" in err,
      f"an unknown coordinate lists the drive's: {err}")
st, out, err = ev("drive load paper-damped; basin w.wheel1 3 4 2 w.wheel2 3 4 2 around cycle")
check(st != 0 and "around cycle" in err, f"around cycle refused on a description: {err}")

# control: the same table as the paper's drive of the table with the dampers
cpng, crep = os.path.join(tmp, "c.png"), os.path.join(tmp, "c")
st, out, err = ev(f"drive load paper-damped; control 17000 T 1 settle 0.5 window 0 0.5 plot "
                  f"{cpng}; report {crep}; drive load paper; save {crep}.ss")
eq(st, 0, err)
check("control" not in open(crep + ".ss").read(),
      "save on the paper's drive replays no comparison made on a description")
st, out2, err = ev("set c1 325 cr 63; control 17000 T 1 settle 0.5")
eq(st, 0, err)
rd = re.findall(r"^\s+17000\s+(none|slip)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)$",
                out, re.M)
rp = re.findall(r"^\s+17000\s+(none|slip)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)$",
                out2, re.M)
check(len(rd) == 2 and len(rp) == 2, f"two rows each:\n{out}\n{out2}")
if len(rd) == 2 and len(rp) == 2:
    for a, b in zip(rd, rp):
        eq(a[:4], b[:4], "sticks, mean tau and slip as the paper's drive's")
        check(abs(float(a[4]) + float(b[5])) < 1 and abs(float(a[5]) + float(b[4])) < 1,
              f"axle.M's extremes the paper's Mshaft's with the other sign: {a} {b}")
    check(int(rd[0][1]) > 20 and rd[1][1] == "0", f"the controller stops the stick-slip: {rd}")
check("axle.M min" in out, "the torque named by the description")
# its figure and the report's section: the same numbers as the paper's drive's
check(os.path.getsize(cpng) > 10000, "control plot FILE writes the description's figure")
with open(crep + ".md") as f:
    md = f.read()
rr = re.findall(r"^\| 17000 \| (none|slip) \| (\d+) \| (\S+) \| (\S+) \| (\S+) \.\. (\S+) \| "
                r"(\d+) \| (.+) \|$", md, re.M)
check("## 5. The slip controller" in md and "axle.M min .. max [Nm]" in md and len(rr) == 2,
      f"the report's control section:\n{md}")
if len(rr) == 2 and len(rp) == 2:
    for a, b in zip(rr, rp):
        eq((a[1], a[2], a[3]), (b[1], f"{float(b[2]):.4f}", f"{float(b[3]):.4f}"),
           "the report's sticks, tau and slip: the paper's drive's")
        check(abs(float(a[5]) + float(b[4])) <= 1, f"the report's axle.M max {a} {b}")
check(re.search(r"w\.wheel1 \(rad/s\) and axle\.M \(Nm\) from 0 to 0\.5 s of drive "
                r"paper-damped", md), f"the figure's caption in the report:\n{md}")

# fit: a ring-down the program computes, noise added, fitted from a wrong start
rec = os.path.join(tmp, "rd.csv")
st, out, err = ev(f"drive load paper-damped; set M0 15000; set dt 0.001; run 0.4; "
                  f"export {rec} t w.wheel1 axle.M")
eq(st, 0, err)
with open(rec) as f:
    r = list(csv.reader(f))
rnd = random.Random(11)
with open(rec, "w") as f:
    f.write(",".join(r[0]) + "\n")
    for row in r[1:]:
        f.write(f"{row[0]},{float(row[1]) + rnd.gauss(0, 2.5e-4)!r},"
                f"{float(row[2]) + rnd.gauss(0, 10)!r}\n")
st, out, err = ev(f"drive load paper-damped; set M0 15000; set dt 0.001; set axle.c 200; "
                  f"fit axle.c to {rec} t w.wheel1 axle.M apply; show axle.c")
eq(st, 0, err)
m = re.search(r"^\s+axle\.c\s+200\s+(\S+)\s+(\S+)\s+Nms/rad$", out, re.M)
# over seeds 0 .. 7 (fit - 325) / se had mean -0.03 and deviation 0.96: within 2 se
check(m and abs(float(m.group(1)) - 325) <= 2 * float(m.group(2)) and float(m.group(2)) < 40,
      f"axle.c back to 325 within twice its standard error:\n{out}")
check("sens var: the Jacobian from the variational" in out,
      f"the output says the sensitivities are the variational ones:\n{out}")
check(m and re.search(r"^axle\.c = %s" % re.escape(m.group(1))[:6], out, re.M),
      f"apply sets it:\n{out}")
# from T0 to T1: the record's rows in that window only, the run from its first time
st, out, err = ev(f"drive load paper-damped; set M0 15000; fit axle.c to {rec} t w.wheel1 "
                  f"from 0 to 0.15 sens fd")
check(st == 0 and "151 times (t 0 .. 0.15 s) x 1 series" in out, f"the window:\n{out}{err}")
st, out, err = ev(f"drive load paper-damped; fit axle.c to {rec} t w.wheel1 from 0.2 to 0.1")
check(st != 0 and "accepted T0 < T1" in err, f"an empty window refused: {err}")
st, out, err = ev(f"drive load paper-damped; fit axle.c to {rec} t w.wheel1 sens exact")
check(st != 0 and "sens 'exact': accepted var or fd" in err, f"sens exact refused: {err}")
st, out, err = ev(f"drive load paper-damped; fit axle.q to {rec} t w.wheel1")
check(st != 0 and "axle.q" in err, f"an unknown parameter: {err}")

# fit law on a contact: the same fit as the paper's table law (the same start values),
# applied to that contact only
law = "fit law paper to ../../share/examples/adhesion-measured.csv sigma sigma"
st, out, err = ev(f"drive load paper-damped; {law} contact wheel2c apply; show wheel2c.tau0 "
                  f"wheel1c.tau0")
eq(st, 0, err)
st, out2, err = ev(law)
eq(st, 0, err)
m = re.search(r"^\s+tau0\s+0\.1\s+(\S+)\s", out, re.M)
m2 = re.search(r"^\s+tau0\s+0\.1\s+(\S+)\s", out2, re.M)
check(m and m2 and m.group(1) == m2.group(1), f"the contact's fit is the table law's:\n{out}")
check(out.startswith("contact wheel2c of drive paper-damped:"), "says which contact")
m3 = re.search(r"^wheel2c\.tau0 = (\S+)", out, re.M)
check(m and m3 and abs(float(m3.group(1)) - float(m.group(1))) < 1e-8
      and re.search(r"^wheel1c\.tau0 = 0\.1$", out, re.M), f"apply sets wheel2c's only:\n{out}")
check("tangent construction" not in out, "no paper construction on a description")
st, out, err = ev(f"drive load split-adhesion; {law}")
check(st != 0 and "contact NAME" in err and "wheel1c, wheel2c" in err, f"which contact: {err}")
st, out, err = ev(f"drive load split-adhesion; {law} contact wheel1c")
check(st != 0 and "polach law, not the paper law" in err, f"the contact's own law: {err}")

done("cli_drive_basin")
