"""Coexisting attractors through the real program (Km = -10000): `sweep ...
follow both` stays on rolling going up and on the 40 Hz cycle (0.025563 s at
15050 Nm) going down, in the same table, the CSV and the JSON with the
direction per row; `basin` at M0 = 15000 around the 40 Hz cycle's state finds
rolling and the cycle (0.025602 s), and one category at 14500; shards put
together give the whole CSV; `plot sweep` and `plot basin` draw them; bad
input is refused with a message naming the value; `save` replays both."""
import csv
import io
import json
import os
import tempfile

from sslib import ev, run, eq, check, done

TMP = tempfile.mkdtemp()


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


def near(got, want, tol, what):
    check(got is not None and abs(got - want) <= tol, f"{what}: got {got}, want {want} +- {tol}")


# ---- sweep ... follow --------------------------------------------------------------
fc, fj, fp = (os.path.join(TMP, n) for n in ("f.csv", "f.json", "f.png"))
rc, out, err = ev(f"sweep M0 14850 15650 5 follow both transient 3 to {fc}; plot sweep to {fp}")
eq((rc, err), (0, ""), "sweep follow: status")
rows = [l.split() for l in out.splitlines() if l.split()[:1] in (["up"], ["down"]) and len(l.split()) > 3]
eq(len(rows), 10, f"ten rows (5 up, 5 down):\n{out}")
eq([r[0] for r in rows], ["up"] * 5 + ["down"] * 5, "directions")
eq([num(r[1]) for r in rows], [14850, 15050, 15250, 15450, 15650, 15650, 15450, 15250, 15050, 14850],
   "up in increasing, down in decreasing M0")
by = {(r[0], num(r[1])): r for r in rows}
eq(by[("up", 15050)][2], "steady", "up at 15050: still rolling (below the Hopf point 15138.6)")
check(by[("up", 15250)][2] != "steady", f"up at 15250: left rolling: {by[('up', 15250)]}")
eq(by[("down", 15050)][2], "cycle", "down at 15050: still on the 40 Hz cycle")
near(num(by[("down", 15050)][3]), 0.0255633, 2e-6, "down at 15050: period")
eq(by[("down", 14850)][2], "steady", "down at 14850: rolling (below the Neimark-Sacker point 14919)")
check("up: steady at M0 = 15050, cycle" in out, f"the up sweep's jump is named:\n{out}")
check("down: cycle 0.025563" in out and "steady at 14850 Nm" in out, f"the down sweep's jump:\n{out}")
with open(fc) as f:
    crow = list(csv.DictReader(f))
eq(len(crow), 10, "csv: ten rows")
eq(list(crow[0].keys())[:4], ["direction", "index", "M0 [Nm]", "attractor"], "csv header")
c = {(r["direction"], num(r["M0 [Nm]"])): r for r in crow}
near(num(c[("down", 15050)]["period [s]"]), 0.0255633, 2e-6, "csv period")
near(num(c[("down", 15050)]["w1_max [rad/s]"]), 3.8120, 2e-3, "csv w1 max")
eq(c[("up", 15050)]["attractor"], "steady", "csv up 15050")
near(num(c[("up", 15050)]["slip [m/s]"]), 0.021036, 2e-5, "csv: the steady state's slip")
check(os.path.getsize(fp) > 1000, "plot sweep of a following sweep wrote a PNG")
rc, out, err = ev(f"sweep M0 15000 15100 2 follow down transient 1 to {fj}")
eq((rc, err), (0, ""), "sweep follow down: status")
with open(fj) as f:
    d = json.load(f)
eq((d["kind"], d["parameter"], d["n"]), ("follow", "M0", 2), "json head")
eq([(p["direction"], p["value"]) for p in d["points"]], [("down", 15100), ("down", 15000)], "json rows")
eq(d["points"][0]["attractor"], "steady", "json: from the initial state at 15100 (below the Hopf point)")

# ---- basin ---------------------------------------------------------------------------
bj, b1, b2, ball, bp = (os.path.join(TMP, n) for n in ("b.json", "b1.csv", "b2.csv", "b.csv", "b.png"))
cyc = "set M0 15650; limitcycle; set M0 15000"
grid = "basin twist -0.003 0.005 5 w1 2.6 3.8 3 around cycle"
rc, out, err = ev(f"{cyc}; {grid} to {bj}; plot basin to {bp}; plot list")
eq((rc, err), (0, ""), "basin: status")
cats = [l.split() for l in out.splitlines() if l.split()[:2] in (["0", "steady"], ["1", "cycle"])]
eq(len(cats), 2, f"two categories:\n{out}")
if len(cats) == 2:
    near(num(cats[1][2]), 0.025602, 2e-6, "the cycle's period")
    check(cats[0][-1] == "m/s" and num(cats[0][-2]) and abs(num(cats[0][-2]) - 0.02028) < 1e-4,
          f"rolling's slip: {cats[0]}")
maprows = [l.split() for l in out.splitlines() if len(l.split()) == 2 and set(l.split()[1]) <= set("01")
           and len(l.split()[1]) == 5]
eq(len(maprows), 3, f"the character map has 3 rows:\n{out}")
if len(maprows) == 3:
    eq(maprows[1], ["3.2", "01100"], "w1 = 3.2: the cycle near its own twist, rolling at the edges")
    check(all(r[1][0] == "0" and r[1][4] == "0" for r in maprows), "the edges in twist roll")
with open(bj) as f:
    d = json.load(f)
eq((d["kind"], d["coordinates"], d["units"], d["n"], d["around"]),
   ("basin", ["twist", "w1"], ["rad", "rad/s"], [5, 3], "cycle"), "json head")
eq([c["attractor"] for c in d["categories"]], ["steady", "cycle"], "json categories")
near(d["categories"][1]["period"], 0.025602, 2e-6, "json: the cycle's period")
eq(len(d["points"]), 15, "json: every point")
eq(sum(c["count"] for c in d["categories"]), 15, "json: counts add up")
check(os.path.getsize(bp) > 1000, "plot basin wrote a PNG")
check("Basins over twist" in out and "basin" in out.split("wrote")[-1], "plot list names the basin figure")
# two shards give the whole grid's CSV
rc, out1, err1 = ev(f"{cyc}; {grid} transient 3 shard 1/2 to {b1}")
rc2, out2, err2 = ev(f"{cyc}; {grid} transient 3 shard 2/2 to {b2}")
rc3, out3, err3 = ev(f"{cyc}; {grid} transient 3 to {ball}")
eq((rc, rc2, rc3, err1, err2, err3), (0, 0, 0, "", "", ""), "shards: status")
with open(b1) as f1, open(b2) as f2, open(ball) as f3:
    a, b, w = f1.read(), f2.read(), f3.read()
eq(a + b, w, "shard 1/2 + shard 2/2 = the whole CSV")
check("part 1 of 2: points 0 .. 6 of 15" in out1, f"the part is named:\n{out1}")
hdr = next(csv.reader(io.StringIO(w)))
eq(hdr[:7], ["index", "i1", "i2", "twist [rad]", "w1 [rad/s]", "category", "label"], "csv header")
# only rolling below the Neimark-Sacker point
rc, out, err = ev(f"set M0 15650; limitcycle; set M0 14500; {grid} transient 3")
eq((rc, err), (0, ""), "basin at 14500: status")
check(" 0  steady " in out and " 1  cycle" not in out and "15 (100%)" in out,
      f"at 14500 every start state rolls:\n{out}")

# ---- errors ------------------------------------------------------------------------------
for cmd, msg in [
    ("basin w1 0 1 2 w1 0 1 2", "-e:1: basin: w1 is already the first coordinate"),
    ("basin w3 0 1 2 w1 0 1 2", "-e:1: basin: unknown coordinate 'w3': accepted w1, w2, wr (rad/s), "
     "twist (axle, phi2 - phi1, rad), rtwist (motor shaft, phir - u phi2, rad)"),
    ("basin w1 0 1 2 w2 0 1 2 around cycle", "-e:1: basin: around cycle needs a limit cycle: use "
     "limitcycle first"),
    ("basin w1 0 1 2 w2 0 1 2 around there", "-e:1: basin: around 'there': accepted initial (eq 19 "
     "and the initial-state parameters), steady (the stable steady state) or cycle (the last limit "
     "cycle's section state)"),
    ("basin w1 0 1 2.5 w2 0 1 2", "-e:1: basin: N1 (points) = 2.5: expected a whole number from 1 to 10000"),
    ("basin w1 0 1 2 w2 0 1 2 shard 3/2", "-e:1: basin: shard '3/2': expected K/N with 1 <= K <= N "
     "(part K of N, e.g. 1/4)"),
    ("set M0 16000; basin w1 0 1 2 w2 0 1 2 around steady", "-e:1: basin: no stable sliding "
     "steady state at these parameters to take the other coordinates from (use the initial state)"),
    ("plot basin to x.png", "-e:1: plot: no basin yet: use basin first (help basin)"),
    ("sweep M0 15000 15100 3 follow sideways", "-e:1: sweep: unexpected 'sideways': a following sweep "
     "accepts up, down or both, transient T, threads K (1 or 2: a direction is sequential), first K, to FILE"),
    ("sweep M0 15100 15000 3 follow", "-e:1: sweep: FROM = 15100, TO = 15000: a following sweep needs "
     "FROM < TO (follow up, down or both says where it starts)"),
    ("sweep M0 15000 15100 3 follow threads 3", "-e:1: sweep: threads K = 3: expected a whole number "
     "from 1 to 2"),
    ("sweep M0 15000 15100 1 follow", "-e:1: sweep: N (points) = 1: expected a whole number from 2 to 10000"),
]:
    rc, out, err = ev(cmd)
    check(rc != 0 and err.splitlines()[:1] == [msg], f"{cmd!r}: {err!r}, want {msg!r}")

# ---- save replays both -------------------------------------------------------------------
sp = os.path.join(TMP, "s.ss")
rc, out, err = ev(f"sweep M0 15000 15100 2 follow up transient 1; {cyc}; basin twist -0.003 0.005 3 "
                  f"w1 3 3.4 2 around cycle transient 1; save {sp}")
eq((rc, err), (0, ""), "save: status")
with open(sp) as f:
    saved = f.read()
check("sweep M0 15000 15100 2 follow up transient 1" in saved and
      "basin twist -0.003 0.005 3 w1 3 3.4 2 around cycle transient 1" in saved and
      saved.index("limitcycle") < saved.index("basin"), f"save keeps both, in order:\n{saved}")
rc2, out2, err2 = run("-q", sp)
eq((rc2, err2), (0, ""), "replay: status")
strip = lambda t: [l for l in t.splitlines() if not l.startswith("(")]
eq(strip(out2), strip(out), "the replay prints the same")

done("cli_basin")
