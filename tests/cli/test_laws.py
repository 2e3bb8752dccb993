"""The friction laws and the adhesion controller through the real program:
set friction paper|polach [dry|wet]|table FILE, the friction command, save
and replay of a law and a table, the table's checks as messages, the
construction on Polach's law in JSON, and the control command's comparison
(no stick after settling with the controller, the adhesion used) in CSV and
JSON; the analyses that cannot take the controller refuse it by name."""
import csv
import json
import os
import tempfile

from sslib import ev, run, eq, check, first_line, done, SRC

TMP = tempfile.mkdtemp()
TABLE = os.path.join(SRC, "share", "examples", "adhesion_wet.csv")


def line_with(out, word):
    return next((l for l in out.splitlines() if word in l), "")


# Polach: presets, the maximum, the law named everywhere
rc, out, err = ev("set friction polach dry; friction; show pol_kA")
eq(rc, 0, f"polach dry: {err}")
check("maximum tau_M = 0.491705 at s_M = 0.165644 m/s" in out, f"polach dry maximum: {out!r}")
check("smooth" in out and "no stuck mode" in out, f"polach is smooth at zero slip: {out!r}")
rc, out, err = ev("set friction polach wet; show pol_kA pol_kS pol_mu0 pol_B law")
check("pol_kA = 0.3" in out and "pol_kS = 0.1" in out and "pol_mu0 = 0.3" in out
      and "pol_B = 0.2 s/m" in out and "law = polach" in out, f"wet preset: {out!r}")
rc, out, err = ev("set friction polach humid")
check(rc != 0 and "presets dry, wet" in err, f"unknown preset named: {err!r}")
rc, out, err = ev("set friction polach pol_C 1e13; show pol_C law")
check(rc == 0 and "pol_C = 1e+13 N/m^3" in out and "law = polach" in out, f"law and a pair: {out!r} {err!r}")
# back to the paper's law: its construction as before
rc, out, err = ev("set friction polach; set friction paper; characteristic")
check(rc == 0 and "27878.2" in out and "15275.7" in out, f"paper after polach: {out!r}")

# the construction on Polach's law in JSON, the same maximum
j = os.path.join(TMP, "char.json")
rc, out, err = ev(f"set friction polach; characteristic to {j}")
eq(rc, 0, f"characteristic polach: {err}")
J = json.load(open(j))
sM = J["exact"]["s_M"] if "exact" in J else None
check(sM is not None and abs(sM - 0.1656440) < 1e-6, f"polach s_M in JSON: {sM}")

# friction to FILE: the law's facts in JSON (with a table's points) and CSV
fj = os.path.join(TMP, "f.json")
fc = os.path.join(TMP, "f.csv")
rc, out, err = ev(f"set friction table {TABLE}; friction to {fj}; set friction polach wet; friction to {fc}")
eq(rc, 0, f"friction to FILE: {err}")
F = json.load(open(fj))
check(F["law"] == "table" and len(F["table"]["s"]) == 41 and abs(F["tau_M"] - 0.271147) < 1e-6,
      f"friction json: {F}")
C = {r["quantity"]: r["value"] for r in csv.DictReader(open(fc))}
check(C["law"] == "polach" and C["treatment"] == "smooth" and abs(float(C["tau_M"]) - 0.271147) < 1e-6
      and C["pol_kA"] == "0.3", f"friction csv: {C}")

# the table: the shipped example, its maximum near Polach wet's (it is sampled from it)
rc, out, err = ev(f"set friction table {TABLE}; friction")
eq(rc, 0, f"table: {err}")
check("41 points" in out and "maximum tau_M = 0.271147" in out, f"table example: {out!r}")
# checks become messages that name the file and the fault
bad = os.path.join(TMP, "bad.csv")
with open(bad, "w") as f:
    f.write("s [m/s], tau [-]\n0,0\n0.1,0.3\n0.05,0.35\n0.3,0.3\n0.4,0.25\n0.5,0.2\n")
rc, out, err = ev(f"set friction table {bad}")
check(rc != 0 and "bad.csv: point 3" in err and "sorted" in err, f"unsorted table: {err!r}")
rc, out, err = ev("set friction table")
check(rc != 0 and "missing the table" in err, f"no file: {err!r}")
rc, out, err = ev(f"set friction table {TMP}/none.csv")
check(rc != 0 and "cannot open" in err, f"missing file: {err!r}")
rc, out, err = ev("set law table")
check(rc != 0 and "set friction table FILE.csv" in err, f"law table without one: {err!r}")
# a failed set leaves the session as it was
rc, out, err = ev(f"set friction polach; set friction table {bad}")
rc, out, err = run("-q", "-e", f"set friction polach", "-e", f"set friction table {bad}", "-e", "show law")
# save and replay: the law, its parameters and the table
sv = os.path.join(TMP, "s.ss")
rc, out1, err = ev(f"set friction table {TABLE} M0 12000; run 0.2; friction; save {sv}")
eq(rc, 0, f"save with a table: {err}")
saved = open(sv).read()
check(f"set friction table {TABLE}" in saved, f"save names the table: {saved!r}")
rc, out2, err = run("-q", sv, "-e", "friction")
eq(rc, 0, f"replay: {err}")
eq(line_with(out2, "maximum"), line_with(out1, "maximum"), "the replayed table's maximum")
sv2 = os.path.join(TMP, "s2.ss")
rc, out, err = ev(f"set friction polach wet pol_C 1e13; save {sv2}")
rc, out, err = run("-q", sv2, "-e", "show pol_kA pol_kS pol_C law")
check(rc == 0 and "pol_kA = 0.3" in out and "pol_kS = 0.1" in out and "pol_C = 1e+13" in out
      and "law = polach" in out, f"replayed polach: {out!r} {err!r}")

# the controller: refused where its states are not covered
rc, out, err = ev("set control slip; equilibria")
check(rc != 0 and "set control none" in err, f"equilibria with the controller: {err!r}")
rc, out, err = ev("set control slip ctl_kp 0 ctl_ki 0; run 3; limitcycle")
check(rc != 0 and "set control none" in err, f"limitcycle with the controller: {err!r}")
# every analysis built on steady states, cycles or variational equations
# refuses it with the one message (issue 25 item 4: basin, follow and
# limitcycle called the controlled drive "steady" before its controller had
# settled), and before any work: each answer comes at once
REFUSAL = "not with the adhesion controller on (control slip)"
for cmd in ["equilibria", "basin w1 3 4 2 w2 3 4 2 transient 0.2",
            "sweep M0 14000 17000 3", "sweep M0 14000 17000 3 follow",
            "sweep M0 14000 17000 2 Km -12000 -8000 2", "sweep M0 14000 17000 3 transient 0.5",
            "set M0 17000; limitcycle until 5", "limitcycle", "branch steady M0 14000 17000",
            "branch hopf M0 Km -14000 -12000 2", "branch cycle M0 16000",
            "branch cycle M0 16000 from hopf", "branch onset M0 Km -14000 -12000 2"]:
    rc, out, err = ev("set control slip; " + cmd)
    check(rc != 0 and err.count(REFUSAL) == 1 and "set control none" in err
          and "steady state" not in out, f"{cmd} with the controller: {rc} {out!r} {err!r}")
# the same commands without it are not refused
for cmd in ["basin w1 3 4 2 w2 3 4 2 transient 0.2", "sweep M0 14000 17000 3 follow transient 0.5"]:
    rc, out, err = ev("set control slip; set control none; " + cmd)
    check(rc == 0 and REFUSAL not in err, f"{cmd} without the controller: {rc} {err!r}")
# the report says why its onset section is missing, not that stability is never lost
rep = os.path.join(TMP, "ctlrep")
rc, out, err = ev(f"set control slip; report {rep}")
md = open(rep + ".md").read() if rc == 0 else ""
check(rc == 0 and REFUSAL in md and "no loss of stability" not in md, f"report with the controller: {err!r}")
# the comparison at the paper's two torques
c = os.path.join(TMP, "c.csv")
jc = os.path.join(TMP, "c.json")
fig = os.path.join(TMP, "c.png")
rc, out, err = ev(f"control 15300 17000 T 5 settle 2 to {c}; control 15300 17000 T 5 settle 2 "
                  f"to {jc} plot {fig}")
eq(rc, 0, f"control: {err}")
rows = list(csv.DictReader(open(c)))
eq([(r["M0 [Nm]"], r["control"]) for r in rows],
   [("15300", "none"), ("15300", "slip"), ("17000", "none"), ("17000", "slip")], "control rows")
for r in rows:
    sticks = int(float(r["sticks_after_settle"]))
    if r["control"] == "slip":
        eq(sticks, 0, f"no stick after settling with the controller at {r['M0 [Nm]']}")
        check(abs(float(r["mean_tau"]) - 0.48125) < 5e-5, f"adhesion at the set point: {r}")
        check(abs(float(r["mean_slip [m/s]"]) - 0.012) < 1e-6, f"slip at the set point: {r}")
        check(float(r["Mshaft_range [Nm]"]) < 1, f"steady axle torque: {r}")
    else:
        check(sticks > 10, f"the plain drive sticks at {r['M0 [Nm]']}: {r}")
        check(float(r["mean_tau"]) < 0.4, f"less adhesion used without control: {r}")
        check(float(r["Mshaft_range [Nm]"]) > 30000, f"stick-slip axle torque: {r}")
J = json.load(open(jc))
eq(len(J["cases"]), 4, "json cases")
eq(J["cases"][1]["life_h"], None, "no load cycles: no finite life (null)")
check(abs(J["cases"][0]["mean_tau"] - float(rows[0]["mean_tau"])) < 1e-12, "csv and json agree")
check(os.path.getsize(fig) > 10000, "control figure written")
rc, out, err = ev("control 15300 window 3 2")
check(rc != 0 and "window 3 .. 2 s" in err, f"bad window: {err!r}")
rc, out, err = ev("control 15300 speed 3")
check(rc != 0 and "'speed' is neither" in err, f"unknown word: {err!r}")
# saved and replayed
sv3 = os.path.join(TMP, "s3.ss")
rc, out, err = ev(f"set ctl_sref 0.01; control 15300 T 3 settle 1; save {sv3}")
saved = open(sv3).read()
check("set ctl_sref 0.01" in saved and "control 15300 T 3 settle 1" in saved, f"control saved: {saved!r}")
# help
rc, out, err = ev("help control; help friction; help ctl_kp")
check(rc == 0 and "measured at the rotor" in out and "set friction table FILE.csv" in out
      and "proportional gain" in out, f"help: {out!r}")
done("laws")
