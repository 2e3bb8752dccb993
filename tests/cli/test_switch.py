"""Branch switching and the nonsmooth points through the real program:
`branch cycle M0 TO switch PD1` starts the period-doubled branch at the
period doubling of the 0.329 s cycle of the irregular region (M0 = 15220 Nm
followed down: PD1 near 15218.97 Nm), twice the returns and twice the period;
a label that is no PD or BP, one that does not exist, BP1 on a branch
without a branch point, another parameter are refused naming what is
accepted; the changes of the event sequence of the
paper's 6 Hz branch are named (GS1, CS1, CS2) in the table, the JSON and the
CSV; plot branch draws the labelled branch; save replays the switch."""
import csv
import json
import os
import tempfile

from sslib import ev, eq, check, done, run

TMP = tempfile.mkdtemp()


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


def near(got, want, tol, what):
    check(got is not None and abs(got - want) <= tol, f"{what}: got {got}, want {want} +- {tol}")


def rows_of(text):
    rows = []
    for l in text.splitlines():
        w = l.split()
        if len(w) >= 7 and num(w[0]) and num(w[1]) and w[5] in ("stable", "unstable"):
            rows.append((num(w[0]), num(w[1]), w[5], w[6]))
    return rows


# ---- period doubling in the irregular region above the Hopf point --------------------
# One process (-k: on after an error) for the refusals at the primary branch, the switch
# and save; the primary branch takes 2 s, and an error keeps the session.
START = "set M0 15220; run 10; limitcycle; branch cycle M0 15205 points 14"
js = pd2 = os.path.join(TMP, "pd2.json")
ss = os.path.join(TMP, "s.ss")
rc, out, err = ev(f"{START}; branch cycle M0 15205 switch CS1; branch cycle M0 15205 switch PD7; "
                  f"branch cycle M0 15205 switch PD1 points 5 to {js}; save {ss}", "-k", timeout=120)
errs = err.splitlines()
eq((rc, len(errs)), (1, 2), f"the two refusals, and no other error: {err}")
# ---- refusals -------------------------------------------------------------------------
check(errs[:1] and "CS1 is a change of the event sequence, not a point to switch branches at: "
      "accepted a period doubling (PD) or a branch point (BP)" in errs[0],
      f"a start at a change of the event sequence is refused: {rc} {err}")
check(errs[1:] and "no special point 'PD7' (it has CS1, PD1)" in errs[1],
      f"a label that is not there is refused, naming those there are: {err}")
check("PD1   period doubling (a multiplier at -1) at M0 = 15219" in out,
      f"the primary branch's period doubling is labelled PD1:\n{out}")
line = [l for l in out.splitlines() if l.startswith("Switching at PD1")]
check(len(line) == 1, f"the switch is reported:\n{out}")
if line:
    w = line[0].replace(",", " ").replace(":", " ").split()
    # Switching at PD1 M0 = 15218.972 Nm ... period 0.3290052 s ... period 0.6579855 s
    per = [num(w[i + 1]) for i in range(len(w) - 1) if w[i] == "period" and num(w[i + 1])]
    check(len(per) == 2, f"both periods printed: {line[0]}")
    if len(per) == 2:
        near(per[0], 0.32900, 2e-5, "the primary's period at PD1")
        near(per[1], 2 * per[0], 1e-4 * 2 * per[0], "the doubled cycle's period: twice the primary's")
    check("2 returns a period" in line[0], f"the doubled cycle returns twice: {line[0]}")
part = out.split("Switching at PD1", 1)[-1]
rows = rows_of(part)
check(len(rows) >= 4, f"the doubled branch's points:\n{part}")
check(all(r[3] == "2/2" for r in rows), f"two stick entries of each wheel a doubled period: {rows}")
check(all(abs(r[1] - 0.658) < 0.001 for r in rows), f"periods near 2 x 0.329 s: {rows}")
check(rows and rows[0][2] == "stable", f"the doubled cycle is stable next to the point: {rows[:2]}")
if os.path.exists(js):
    d = json.load(open(js))
    eq(d["returns"], 2, "the JSON says two returns a period")
    near(d["points"][0]["period"], 0.65799, 2e-4, "the JSON's first doubled period")
else:
    check(False, "the JSON was written")

rc, out, err = ev("set M0 15300; limitcycle; branch cycle M0 15290 points 3; "
                  "branch cycle Km -9000 switch PD1")
check(rc != 0 and "the branch is in M0, not Km" in err, f"another parameter is refused: {err}")
rc, out, err = ev("set M0 15300; limitcycle; branch cycle M0 15290 points 3; "
                  "branch cycle M0 15280 switch BP1")
check(rc != 0 and "switch BP1: the branch has no branch point (BP: a real multiplier passing +1 "
      "that is not a fold of cycles) among its 3 cycles" in err and "(its special points: none)" in err,
      f"switch BP1 on a branch without a branch point is refused, saying why: {err}")
rc, out, err = ev("branch cycle M0 15205 switch PD1")
check(rc != 0 and "no branch of cycles yet" in err, f"no branch yet: {err}")
rc, out, err = ev("set M0 15300; limitcycle; branch cycle M0 15290 points 3 from x switch PD1")
check(rc != 0 and "give one start" in err, f"from and switch together are refused: {err}")

# ---- the nonsmooth points of the 6 Hz branch named ------------------------------------
js = os.path.join(TMP, "b6.json")
cs = os.path.join(TMP, "b6.csv")
png = os.path.join(TMP, "b6.png")
rc, out, err = ev(f"limitcycle; branch cycle M0 15250 to {js}; branch cycle M0 15250 to {cs}; "
                  f"plot branch to {png}", timeout=120)
eq((rc, err), (0, ""), "6 Hz branch: status")
for lab, name in (("GS1", "grazing-sliding at M0 = 15288.0"), ("CS1", "crossing-sliding at M0 = 15260.2"),
                  ("CS2", "crossing-sliding at M0 = 15258.3")):
    i = out.find(f"  {lab}   the event sequence changes")
    check(i >= 0 and name in out[i:i + 600], f"{lab} named {name}:\n{out}")
check("stable on both sides" in out and "(the multipliers jump)" in out and "(no jump)" in out,
      f"the multipliers and the stability on both sides:\n{out}")
if os.path.exists(js):
    d = json.load(open(js))
    ev_ = [s for s in d["special"] if s["kind"] == "event sequence"]
    eq([s["label"] for s in ev_[:3]], ["GS1", "CS1", "CS2"], "the JSON's labels")
    eq([s.get("nonsmooth") for s in ev_[:3]], ["grazing-sliding", "crossing-sliding", "crossing-sliding"],
       "the JSON names them")
    if ev_:
        s0 = ev_[0]
        check(s0["wheel"] == 2 and abs(s0["lo"] - s0["hi"]) < 2e-3 and abs(s0["lo"] - 15288.09) < 0.02,
              f"GS1 bracketed in the JSON: {s0}")
        check(s0["stability_lo"] == s0["stability_hi"] == "stable" and s0["mu_jump"] is True,
              f"GS1's multipliers in the JSON: {s0}")
        check(abs(s0["mu_lo"] - 0.1885) < 2e-3 and abs(s0["mu_hi"] - 0.1893) < 2e-3,
              f"GS1's |mu| on both sides: {s0}")
else:
    check(False, "the JSON was written")
if os.path.exists(cs):
    r = list(csv.reader(open(cs)))
    eq(r[0][-1], "special", "the CSV's last column")
    labs = [x[-1] for x in r[1:] if x[-1]]
    check(labs[:3] == ["GS1", "CS1", "CS2"], f"the CSV marks the points after each change: {labs}")
else:
    check(False, "the CSV was written")
check(os.path.exists(png) and os.path.getsize(png) > 1000, "plot branch draws it")

# ---- save replays the switch (saved by the first session) -----------------------------
saved = open(ss).read() if os.path.exists(ss) else ""
check(f"\nbranch cycle M0 15205 points 14\nbranch cycle M0 15205 switch PD1 points 5 to {pd2}\n" in saved
      and "switch CS1" not in saved and "PD7" not in saved,
      f"the switch is saved after its primary branch, the refused lines not:\n{saved}")
with open(pd2) as f:
    first = f.read()
os.remove(pd2)
rc, out, err = run("-q", ss, timeout=120)
eq((rc, err), (0, ""), "the saved script replays")
check("Switching at PD1" in out, f"and switches again:\n{out}")
with open(pd2) as f:
    eq(f.read(), first, "the replay writes the same JSON of the doubled branch")

done("test_switch")
