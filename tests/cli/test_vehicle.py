"""The vehicle's motion and the slip controllers on drive descriptions
through the program: a run-up exported with the vehicle's series (v, a, F,
Wres) whose energy balance closes; the analyses that need a constant speed
refuse by name and offer the constant-speed drive (set vehicle.moving 0),
or say why there is none; vehicle.moving takes 0 or 1; the session's set
control slip puts a controller on a converter, its series named after it."""
import csv
import os
import tempfile

from sslib import check, done, eq, ev

tmp = tempfile.mkdtemp()
f = os.path.join(tmp, "runup.csv")
st, out, err = ev(f"drive load bogie-runup; run 2; export {f} t v a F Wm Dslip Wres Ekin Epot")
eq(st, 0, f"run-up status: {err}")
rows = list(csv.reader(open(f))) if os.path.exists(f) else [[]]
head = rows[0]
eq(head, ["t [s]", "v [m/s]", "a [m/s^2]", "F [N]", "Wm [J]", "Dslip [J]", "Wres [J]",
          "Ekin [J]", "Epot [J]"], "the exported columns")
data = [[float(x) for x in r] for r in rows[1:]]
check(data and data[0][1] == 2.0, "the run-up starts at v = 2 m/s")
check(data and data[-1][1] > 3.5, f"it accelerates: v(2 s) = {data and data[-1][1]}")
# m v' = F - (A + B v + C v^2): the bogie's mass 33.4 t, A 1.2 kN, B 30, C 6,
# its rotating masses' share excepted (they take torque when the wheels
# accelerate): F - R over m bounds a from above while it accelerates
worst = 0
for t, v, a, F, wm, ds, wr, ek, ep in data:
    bal = wm - (ek - data[0][7]) - (ep - data[0][8]) - ds - wr
    worst = max(worst, abs(bal))
check(worst <= 1e-5 * data[-1][4], f"energy balance of the export: {worst} J of {data[-1][4]} J")
mid = data[len(data) // 2]
check(mid[2] <= (mid[3] - 1200 - 30 * mid[1] - 6 * mid[1] ** 2) / 33400 + 1e-9,
      f"a {mid[2]} at most (F - R) / m")

st, out, err = ev("drive load bogie-runup; limitcycle")
check(st != 0 and "limitcycle needs a constant vehicle speed" in err
      and "set vehicle.moving 0" in err, f"limitcycle on a moving vehicle: {err}")
st, out, err = ev("drive load loco4; equilibria")
check(st != 0 and "no one drive" in err and "in pieces" in err,
      f"equilibria on loco4 (no constant-speed drive): {err}")
st, out, err = ev("drive load bogie-runup; set vehicle.moving 0.5")
check(st != 0 and "accepted 0 (constant speed) or 1" in err, f"vehicle.moving 0.5: {err}")
st, out, err = ev("drive load bogie-runup; set vehicle.moving 0; show")
check(st == 0 and "vehicle.moving = 0" in out and " v a F " not in out,
      f"the constant-speed run-up bogie: {err}")

f2 = os.path.join(tmp, "ctl.csv")
st, out, err = ev(f"drive load bogie; set control slip; run 1; export {f2} t conv.Ma conv.xi")
eq(st, 0, f"the bogie under control slip: {err}")
rows = list(csv.reader(open(f2))) if os.path.exists(f2) else [[]]
eq(rows[0], ["t [s]", "conv.Ma [Nm]", "conv.xi [m]"], "the controller's series")
# it starts at the demand, the mean of the two motors' lines at rolling
check(len(rows) > 2 and float(rows[1][1]) == 15300.0, f"Ma(0) = {rows[1:2]}")
done("vehicle")
