"""branch pd through the command line (issue 28): the period doubling PD1 of the 0.33 s cycle
in the irregular region (doc/studies.md section 9: M0 = 15218.97 at Km = -10000) continued in
(M0, Km), kept cheap (a branch of 8 cycles from M0 = 15219.2, curves of at most 5 and of 3 points):
  the table: the start (*) at Km -10000 and the branch's located PD1, every point's critical
    multiplier -1 (to the printed digits) and its angle pi, M0 falling as Km rises (0.14 Nm per
    Nms/rad, as test_c2c_pd measures over Km -10030 .. -9970);
  to FILE.csv: the table's points, every number to the table's digits, the start marked;
  to FILE.json: the kind, the parameters, the ends ("stopped"), the points with their multipliers;
  stop F,B: the curve stopped after one point each way is the full curve's first three points,
    bit for bit, and save writes it as given; the saved script replays in another directory to
    the same JSON, byte for byte;
  bad input: a clear message naming the value, for each argument and option."""
import csv
import json
import os
import re
import shutil
import tempfile

from sslib import run, ev, eq, check, done

d = tempfile.mkdtemp()
setup = "set M0 15219.2; run 3; limitcycle; branch cycle M0 15218.5 points 8"
rc, out, err = ev(setup + "; branch pd M0 Km -10030 -9970 stop 1,1 to pds.json; save s.ss; "
                  "branch pd M0 Km -10030 -9970 points 5 to pd.csv; "
                  "branch pd M0 Km -10030 -9970 at 2", cwd=d, timeout=300)
# the last command is refused (the branch has one special point), after the others ran
check(rc == 1 and "at 2: the branch has 1 special point" in err, f"at 2 refused: {err!r}")

m = re.search(r"PD1 +period doubling \(a multiplier at -1\) at M0 = (\d+)", out)
check(m is not None, f"the branch of cycles has its PD1: {out[-1500:]!r}")
parts = out.split("The period doubling continued in (M0, Km) from the branch's PD at M0 = ")
check(len(parts) == 3, f"two curves printed: {len(parts) - 1}")
parts = parts[:1] + parts[2:] + parts[1:2]  # the full curve, then the stopped one
head = parts[1].splitlines()[0] if len(parts) > 1 else ""
hm = re.match(r"15218\.97, Km from -10030 to -9970 Nms/rad: (\d) points$", head)
npts = int(hm.group(1)) if hm else 0
check(hm and 3 <= npts <= 5, f"the full curve's heading: {head!r}")
rows = [l.split() for l in parts[1].splitlines() if re.match(r"\s+-\d+\.\d\d\*?\s", l)] if len(parts) > 1 else []
eq(len(rows), npts, "its points in the table")
start = [r for r in rows if r[0].endswith("*")]
check(len(start) == 1 and start[0][0] == "-10000.00*" and abs(float(start[0][1]) - 15218.97) < 0.006,
      f"the start at Km -10000, the branch's PD1 15218.97: {start}")
check(all(re.match(r"^-\d\.\d{5}\+0\.00000i$", r[3]) and abs(float(r[3][:8]) + 1) < 5e-4 and
          r[4] == "3.1416" for r in rows),
      f"every point's multiplier -1 and angle pi: {[r[3:5] for r in rows]}")
km = [float(r[0].rstrip("*")) for r in rows]
m0 = [float(r[1]) for r in rows]
check(km == sorted(km) and all(a > b for a, b in zip(m0, m0[1:])),
      f"ordered by Km, M0 falling as Km rises: {list(zip(km, m0))}")
slope = (m0[-1] - m0[0]) / (km[-1] - km[0]) if len(rows) >= 3 else 0
check(-0.16 < slope < -0.12, f"M0 falls 0.14 Nm per Nms/rad: {slope:.4f}")
check(re.search(r"Ends: Km = -\d+\.\d\d: point limit .*Km = -\d+\.\d\d: point limit", parts[1]),
      "both ends at the point limit")

# the CSV: the table's points to its digits
with open(os.path.join(d, "pd.csv")) as f:
    c = list(csv.reader(f))
eq(c[0][:3], ["Km [Nms/rad]", "M0 [Nm]", "period [s]"], "the CSV's columns")
body = c[1:]
eq(len(body), npts, "as many rows in the CSV")
for r, t in zip(body, rows):
    check(f"{float(r[0]):.2f}" == t[0].rstrip("*") and f"{float(r[1]):.3f}" == t[1] and
          f"{float(r[2]):.6f}" == t[2] and f"{float(r[3]):.5f}" == t[3][:8],
          f"CSV row {r[:4]} is the table's {t[:4]}")
eq([r[-1] for r in body].count("1"), 1, "one row marked as the start")

# the stopped curve: the full one's first points (the start and one each way), bit for bit
with open(os.path.join(d, "pds.json")) as f:
    j = json.load(f)
eq((j["kind"], j["p1"], j["p2"], j["unit1"], j["unit2"]), ("PD", "M0", "Km", "Nm", "Nms/rad"),
   "the JSON's kind and parameters")
eq(len(j["points"]), 3, "the stopped curve: the start and one point each way")
check(all(w == "stopped" for w in j["ends_why"]), f"both ends stopped: {j['ends_why']}")
full = {repr(float(r[0])): float(r[1]) for r in body}
check(all(repr(float(q["x2"])) in full and full[repr(float(q["x2"]))] == q["x1"] for q in j["points"]),
      f"the same points as the full curve's, bit for bit: {[(q['x2'], q['x1']) for q in j['points']]}")
check(all(abs(q["mu_re"] + 1) < 5e-4 and q["mu_im"] == 0 and len(q["multipliers"]) >= 2
          for q in j["points"]), "the JSON's multipliers")

# save writes the stopped curve as given; its replay elsewhere writes the same files
with open(os.path.join(d, "s.ss")) as f:
    saved = f.read()
check(saved.endswith("\nbranch cycle M0 15218.5 points 8\n"
                     "branch pd M0 Km -10030 -9970 to pds.json stop 1,1\n"),
      f"the stopped curve saved as computed: {saved[-400:]!r}")
check("(the curve as far as the interrupted one came: stop 1,1)" in parts[2] if len(parts) > 2 else False,
      "the stopped curve says so")
d2 = tempfile.mkdtemp()
shutil.copy(os.path.join(d, "s.ss"), d2)
rc, out2, err2 = run("-q", "s.ss", cwd=d2, timeout=300)
eq((rc, err2), (0, ""), "the replay")
for name in ["pds.json"]:
    with open(os.path.join(d, name), "rb") as f, open(os.path.join(d2, name), "rb") as g:
        check(f.read() == g.read(), f"the replay writes the same {name}")

# bad input: each argument and option named, with what is accepted
for cmd, want in [
        ("branch pd M0 Km -9970 -10030", "-9970"),
        ("branch pd M0 M0 -1 1", "M0 twice: PARAM2 must differ from PARAM1"),
        ("branch pd M0 Km", "FROM2"),
        ("branch pd M0 Km -10030 -9970", "no branch of cycles: branch cycle M0 ... first"),
        ("branch pd M0 Km -10030 -9970 stop 3", "stop '3': expected F,B"),
        ("branch pd M0 Km -10030 -9970 stop 1,x", "stop '1,x': expected F,B"),
        ("branch pd M0 Km -10030 -9970 step 2", "step 2: expected 0.001 .. 0.5"),
        ("branch pd M0 Km -10030 -9970 points 2", "points"),
        ("branch pd M0 Km -10030 -9970 at 1 point 2", "at and point both given"),
        ("branch pd M0 Km -10030 -9970 sideways", "unexpected 'sideways'")]:
    rc, o, e = ev(cmd)
    check(rc == 1 and e.startswith("-e:1: ") and want in e, f"{cmd}: {e!r}")
done("test_branch_pd")
