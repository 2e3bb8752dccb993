"""The commands that work on a run of a drive description besides run,
events and export: plot time and plot phase (the description's series, each
contact's stick phases), plot save, save and its replay (the same numbers),
fatigue on a shaft's torque (the rainflow count, checked against a count of
the exported torque written out here), and the refusal of what does not
apply yet."""
import csv
import io
import os
import re
import tempfile

import pngimg
from sslib import SRC, check, done, eq, ev, run

d = tempfile.mkdtemp()


def path(n):
    return os.path.join(d, n)


# ---- figures ------------------------------------------------------------------------
st, out, err = ev(f"drive load bogie; run 0.5; plot time w.ws1_wheel1 w.ws2_wheel2 | ws1_axle.M "
                  f"to {path('b.png')}; plot phase ws1_axle.twist w.ws1_wheel1 to {path('p.svg')}; "
                  f"plot save {path('p.png')}; plot list", "-v" if False else "-q")
eq(st, 0, f"plot time/phase on the bogie: {err}")
img = pngimg.read(path("b.png"))
check(img[0] == 1200 and img[1] == 800, "the figure's size")
# the four contacts' stick phases in four strips, each in its colour: the
# legend names each (the caption says so in plot list)
m = re.search(r"stick phases shaded, a strip per contact \(ws1_c1: (\d+), ws1_c2: (\d+), "
              r"ws2_c1: (\d+), ws2_c2: (\d+)\)", out)
check(m and all(int(x) > 0 for x in m.groups()), f"the caption counts each contact's stick phases:\n{out}")
check("drive bogie" in out and "time histories" in out.lower(), f"the caption names the drive:\n{out}")
check(os.path.getsize(path("p.svg")) > 1000 and
      re.search(r"Phase portrait \(ws1_axle\.twist, w\.ws1_wheel1\): rate of inertia ws1_wheel1 "
                r"against twist of shaft ws1_axle", out), f"the phase portrait:\n{out}")
check(pngimg.read(path("p.png"))[0] == 1200, "plot save wrote the last figure again")

# the count of stick phases is the events log's: stick entries per contact in the window
st, out, err = ev("drive load oscillator; run 0.5; events; plot time w.wheel | spring.twist to "
                  f"{path('o.png')}; plot list")
sticks = len(re.findall(r"^\s+\S+\s+rail\s+stick\s", out, re.M))
m = re.search(r"stick phases shaded \(rail: (\d+)\)", out)
check(m and int(m.group(1)) == sticks, f"oscillator: {sticks} stick phases in the caption:\n{out}")
# a stuck phase is shaded in the contact's colour (blue) behind w.wheel
img = pngimg.read(path("o.png"))
box = pngimg.crop(img, 140, 80, 800, 180)
cols = {tuple(row[3 * i:3 * i + 3]) for row in box[2] for i in range(box[0])}
check(any(abs(r - 0xc6) < 20 and abs(g - 0xdf) < 20 and abs(b - 0xed) < 20 for r, g, b in cols),
      "the stick phases are shaded light blue")

# what does not apply says so, the session intact
st, out, err = ev("drive load oscillator; run 0.1; plot characteristic to x.png")
check(st != 0 and "no contact of drive oscillator has a tangent construction" in err,
      f"plot characteristic refused (Coulomb's law has no maximum): {err}")
st, out, err = ev("drive load oscillator; run 0.1; plot time w1 to x.png")
check(st != 0 and "'w1' is not a series of drive oscillator" in err, f"a paper series refused: {err}")
st, out, err = ev("drive load oscillator; plot time w.wheel to x.png")
check(st != 0 and "no run on drive oscillator yet" in err, f"no run yet: {err}")

# ---- save and replay ----------------------------------------------------------------
st, out, err = ev(f"set rtol 1e-9; drive load quill; set coupling.c 5000; run 0.3; set motor.M0 9000; "
                  f"save {path('q.ss')}; export {path('a.csv')}")
eq(st, 0, f"save on quill: {err}")
script = open(path("q.ss")).read()
check(re.search(r"^drive load quill$", script, re.M), f"the script loads the drive:\n{script}")
check(re.search(r"^set coupling\.c 5000$", script, re.M) and
      script.index("coupling.c") < script.index("run 0.3") < script.index("motor.M0 9000"),
      f"set before the run, and what was set after it after:\n{script}")
check("rtol 1e-09" in script, "the solver settings")
st, out, err = run(path("q.ss"), "-q", "-e", f"export {path('b.csv')}; save {path('q2.ss')}")
eq(st, 0, f"replay: {err}")
eq(open(path("a.csv")).read(), open(path("b.csv")).read(), "the replayed run's numbers")
eq(open(path("q2.ss")).read(), script, "the replay saves the same script")
# a file's description: loaded again by its absolute path
src = os.path.join(os.environ.get("SS_SOURCE_ROOT", "../.."), "share", "drives", "oscillator.drive")
with open(src) as f, open(path("my.drive"), "w") as g:
    g.write(f.read())
st, out, err = run("-q", "-e", "drive load my.drive; save -", cwd=d)
check(f"drive load {path('my.drive')}" in out, f"a file by its absolute path:\n{out}")

# ---- fatigue ------------------------------------------------------------------------
# The count comes from the turning points on the integrator's dense output,
# not from the output points (issue 25's class of defect: it used to change
# by a third between dt = 0.01 and 0.0001).  The reference: a plain count of
# the torque exported at dt = 1e-4, where the sampled peaks are within about
# 1e-4 of the true ones; the program's count is asked at dt = 0.01.
st, out, err = ev(f"drive load paper-damped; set dt 1e-4; run 3; export {path('f.csv')} t axle.M; "
                  "set dt 0.01; run 3; fatigue")
eq(st, 0, f"fatigue on paper-damped: {err}")
check("turning points on the integrator's dense output (independent of dt)" in re.sub(r"\s+", " ", out),
      f"fatigue says where its reversals come from:\n{out}")
check("Rainflow count (ASTM E1049) of axle.M [Nm]" in out, f"the first shaft's torque:\n{out}")
rows = list(csv.reader(open(path("f.csv"))))[1:]
x = [float(r[1]) for r in rows]
# reversals of the exported torque, and a plain four-point rainflow count of them
rev = [x[0]]
for v in x[1:]:
    if len(rev) >= 2 and ((rev[-1] - rev[-2]) * (v - rev[-1]) > 0 or v == rev[-1]):
        rev[-1] = v
    elif not (len(rev) == 1 and v == rev[0]):
        rev.append(v)
stack, full, ranges = [], 0, []
for v in rev:
    stack.append(v)
    while len(stack) >= 3:
        X, Y = abs(stack[-1] - stack[-2]), abs(stack[-2] - stack[-3])
        if X < Y:
            break
        if len(stack) == 3:  # the start: a half cycle
            ranges.append((Y, 0.5))
            stack.pop(0)
        else:
            ranges.append((Y, 1.0))
            del stack[-3:-1]
for a, b in zip(stack, stack[1:]):
    ranges.append((abs(b - a), 0.5))
cyc = sum(n for _, n in ranges)
m = re.search(r"cycles: (\S+) \((\S+) full and (\S+) half cycles\) from (\d+) reversals", out)
check(m and int(m.group(4)) == len(rev), f"reversals {len(rev)}:\n{out}")
check(m and abs(float(m.group(1)) - cyc) < 1e-9, f"cycles {cyc}:\n{out}")
# Miner's damage with k = 5, 100 MPa at 2e6, d = 0.16 m: 16 M / (pi d^3)
import math
spu = 16 / (math.pi * 0.16 ** 3)
D = sum(n * (r * spu / 100e6) ** 5 / 2e6 for r, n in ranges)
m = re.search(r"damage: (\S+) over", out)
check(m and abs(float(m.group(1)) - D) < 2e-3 * D, f"damage {D:.4g}:\n{out}")
# paper.drive through the description's count, against the paper's own
# recorder (sim_turns.c), at a coarse dt: the same life to its digits
st, out, err = ev("drive load share/drives/paper.drive; set dt 0.01; run 5; fatigue axle.M",
                  cwd=SRC)
st2, out2, err2 = ev("set dt 0.01; run 5; fatigue run")
life = [re.search(r"life: +(\S+) h", o) for o in (out, out2)]
check(all(life) and life[0].group(1) == life[1].group(1) == "8727",
      f"paper.drive's axle and the paper's Mshaft: 8727 h at dt = 0.01:\n{out}\n{out2}")
st, out, err = ev("drive load oscillator; run 0.3; fatigue w.wheel")
check(st != 0 and "not a torque" in err, f"fatigue of a rate refused: {err}")
st, out, err = ev("drive load oscillator; run 0.3; fatigue cycle")
check(st != 0 and "fatigue cycle is not counted on a description yet" in err, f"fatigue cycle refused: {err}")
st, out, err = ev("drive load oscillator; run 0.2 as a; show results")
check(st == 0 and "run 0.2 s on drive oscillator, 201 points" in out,
      f"run T as NAME on a description keeps the run under its name (test_drive_named): {err}")

# ---- report -------------------------------------------------------------------------
st, out, err = ev(f"drive load oscillator; set mu_k 0.25; run 1; events; plot time w.wheel to "
                  f"{path('r.png')}; report {path('rep')}")
eq(st, 0, f"report on the oscillator: {err}")
md = open(path("rep.md")).read()
html = open(path("rep.html")).read()
check(md.startswith("\n# Stick-slip of drive oscillator: report") or
      "# Stick-slip of drive oscillator: report" in md.splitlines()[:3], f"its title:\n{md[:300]}")
check("rail.mu_k = 0.25" in md, "the parameters set since drive load")
check("| rail | wheel | 0.5 | 10000 | Coulomb: mu_s = 0.3, mu_k = 0.25 |" in md, "the contact's law")
fn = re.search(r"\| sliding \| 1 \| (\S+) \|", md)
check(fn and abs(float(fn.group(1)) - math.sqrt(5e4 / 20) / (2 * math.pi)) < 1e-4,
      f"the mode sqrt(k/J)/2pi:\n{md}")
sticks = len(re.findall(r"^\s+\S+\s+rail\s+stick\s", out, re.M))
m = re.search(r"\| rail \| (\d+) \| (\d+) \| 0 \| (\S+) % \| (\w+) \|", md)
check(m and int(m.group(1)) == sticks, f"the run's {sticks} stick phases:\n{md}")
# the time stuck from the closed form (tests/cli/test_drive_oscillator.py): the
# first arc from rest about th_k reaches the rail's rate W at t1 and sticks at
# th1, breaks away at th_s; then slip and stick phases of the cycle in turn
w, W = math.sqrt(5e4 / 20), 0.2 / 0.5
th_k, th_s = 0.5 * 1e4 * 0.25 / 5e4, 0.5 * 1e4 * 0.3 / 5e4
D = th_s - th_k
t1 = math.asin(W / (th_k * w)) / w
t = t1 + (th_s - th_k * (1 - math.cos(w * t1))) / W
stuck = t - t1
t_slip, t_stick = (math.pi + 2 * math.atan(W / (w * D))) / w, 2 * D / W
while t < 1:
    t += t_slip
    stuck += max(0.0, min(t + t_stick, 1) - t)
    t += t_stick
check(m and abs(float(m.group(3)) - 100 * stuck) < 0.06,
      f"{100 * stuck:.2f} % of the time stuck: {m and m.group(3)} %")
check("Figure 1." in md and "drive oscillator" in md, "the figure with its caption")
check("claims" in md and "Tangent construction (paper eqs" not in md and
      "paper prints" not in md, "no comparison with the paper on a description")
check("<img" in html and "</html>" in html, "the HTML embeds the figure")
done("cli_drive_run")
