"""Issue 6: the main job.  share/examples/paper.ss runs as written; the
report's numbers are checked against the paper's with tolerances that follow
from the paper's rounding; every figure the report names exists and is a
valid PNG or SVG; the HTML embeds them; and the README's two set-up commands
are the ones CI runs."""
import csv
import json
import os
import re
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "cli"))
from sslib import EXE, SRC, check, done  # noqa: E402


def near(got, want, tol, what):
    check(got is not None and abs(got - want) <= tol, f"{what}: got {got}, want {want} +- {tol}")

work = tempfile.mkdtemp()
p = subprocess.run([EXE, os.path.join(SRC, "share", "examples", "paper.ss")], cwd=work,
                   capture_output=True, timeout=900,
                   env=dict(os.environ, XDG_STATE_HOME=work))
out, err = p.stdout.decode(), p.stderr.decode()
check(p.returncode == 0, f"paper.ss: exit {p.returncode}\n{err[-2000:]}")
md_path = os.path.join(work, "report.md")
check(os.path.exists(md_path), "report.md written")
md = open(md_path).read() if os.path.exists(md_path) else ""


def section(num):
    m = re.search(rf"^## {num}\..*?(?=^## {num + 1}\.|\Z)", md, re.M | re.S)
    return m.group(0) if m else ""


def table_row(name, sec=2):
    """Cells of a row of a section's tables (section 2: the construction)."""
    for line in section(sec).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] == name:
            return cells
    return None


def number(cell):
    try:
        return float(cell.replace("about", "").strip())
    except (ValueError, AttributeError):
        return float("nan")


# The paper's printed values (eqs 1-9) and the tolerance each carries: the
# paper prints abscissas to 0.01 rad/s and torques to 1 Nm; k0 and Km come
# from rounded inputs and are reproduced exactly by the paper-rounded column.
paper = {  # name: (paper value, tolerance of the paper-rounded column, tolerance of exact)
    "w_M": (3.24, 1e-9, 0.005),
    "m_M": (25231, 0.5, 0.5),
    "w_I": (3.31, 1e-9, 0.005),
    "m_I": (22433, 3, 215),     # 22435 paper-rounded; the exact I lies at 3.3143 (22222)
    "slope": (-49483, 0.5, 0.5),
    "m_R": (27877, 0.5, 1.5),
    "k0": (-66150, 0.5, 7700),  # exact -73792: the 0.04 rad/s interval is really 0.0359
    "M0": (15275, 0.5, 1),
    "Km": (-9931, 0.5, 1150),
}
for name, (val, tol_r, tol_e) in paper.items():
    row = table_row(name)
    check(row is not None and len(row) >= 6, f"report row {name}")
    if not row:
        continue
    exact, rounded, printed = number(row[2]), number(row[3]), number(row[4])
    check(abs(printed - val) <= 0.51, f"{name}: paper column {printed} vs {val}")
    check(abs(rounded - val) <= tol_r, f"{name}: paper-rounded {rounded} vs paper {val} (tol {tol_r})")
    check(abs(exact - val) <= tol_e, f"{name}: exact {exact} vs paper {val} (tol {tol_e})")
    check(len(row[5]) > 20, f"{name}: a reason is given: {row[5]!r}")
row = table_row("intercept")
check(row is not None and number(row[4]) == 188223 and number(row[3]) == 186223
      and "typo" in row[5], f"intercept row names the eq 2 typo: {row}")

# Simulation numbers of section 3 and the claims table.
row = table_row("peak wheel rate, M0 = 15300 Nm")
check(row is not None and abs(number(row[2]) - 4.119) < 0.005, f"peak wheel rate: {row}")
row = table_row("w where the creep ends (slip runs away)")
check(row is not None and abs(number(row[2]) - 3.24) < 0.01, f"creep ends at about 3.24: {row}")
row = table_row("M0 of the motor line through M, Km = -10000")
check(row is not None and abs(number(row[2]) - 15134.6) < 1 and abs(number(row[3]) - 15285) < 1,
      f"the motor line through M relates the boundary to the construction: {row}")
claims = re.findall(r"^\| ([1-8]) \| (.+?) \| (.+?) \| (.+?) \|$", section(3), re.M)
check(len(claims) == 8, f"8 claims checked, found {len(claims)}")
verdicts = {c[0]: c[3] for c in claims}
check(verdicts.get("1", "").startswith("confirmed, by construction"), "claim 1 (zero slip at 3.2 rad/s)")
check(verdicts.get("3", "").startswith("confirmed"), "claim 3 (stick up to 3.24 rad/s) confirmed")
check(verdicts.get("8", "").startswith("confirmed"), "claim 8 (no stick at large M0) confirmed by the wide sweep")
check(verdicts.get("4", "").startswith("differs"), "claim 4 (peak 4.4 rad/s) differs")

# Where stick-slip really starts: the subcritical Hopf point, the 40 Hz
# stick-slip branch stable down to its Neimark-Sacker point, the fold.
m = re.search(r"loses stability at M0 = ([0-9.]+) Nm \(Hopf point", md)
near(float(m.group(1)) if m else None, 15138.61, 0.01, "onset: the Hopf point")
check("The Hopf point is subcritical" in md, "onset: the Hopf point is subcritical")
m = re.search(r"stays stable down to ([0-9.]+) Nm, where a complex pair", md)
near(float(m.group(1)) if m else None, 14919.0, 5, "onset: the Neimark-Sacker point of the stick-slip branch")
m = re.search(r"exist down to ([0-9.]+) Nm, a fold", md)
near(float(m.group(1)) if m else None, 13506, 5, "onset: the fold of the stick-slip branch")
m = re.search(r"a hysteresis band of ([0-9]+) Nm", md)
near(float(m.group(1)) if m else None, 220, 6, "onset: the hysteresis band")

# The onset over Km (branch onset M0 Km -12000 -8000 3): the report's rows.
rows = {r[0]: r for r in (l.strip("|").split("|") for l in md.splitlines()
                          if re.match(r"\| -(12000|10000|8000) \| 1", l))}
check(set(rows) == {" -12000 ", " -10000 ", " -8000 "}, f"onset rows over Km: {sorted(rows)}")
if " -10000 " in rows:
    near(float(rows[" -10000 "][1]), 15138.61, 0.01, "onset over Km: the Hopf point at -10000")
    near(float(rows[" -10000 "][3]), 14919.0, 5, "onset over Km: stable from, at -10000")
if " -8000 " in rows:
    near(float(rows[" -8000 "][3]), 12627.4, 1, "onset over Km: stable from, at -8000")
    near(float(rows[" -8000 "][5]), 2248, 5, "onset over Km: the band at -8000")
check(os.path.exists(os.path.join(work, "onset_Km.csv")), "onset_Km.csv written")
# the Hopf curve of the scan (the default steps: 20 points over Km -12000 .. -8000) and of the
# chart (branch onset ... curves: at least 50 of its own points, issue 28)
hn = [int(x) for x in re.findall(r"^The Hopf curve continued in \(M0, Km\): ([0-9]+) points\.$", out, re.M)]
check(len(hn) == 2 and hn[0] == 20 and 50 <= hn[1] < 100,
      f"the Hopf curves of the onset scan and of the onset chart: {hn} points")

# The main job's branch of cycles: the Neimark-Sacker point and the fold.
with open(os.path.join(work, "branch_cycles_M0.json")) as f:
    BR = json.load(f)
ns = [sp["value"] for sp in BR["special"] if sp["kind"] == "Neimark-Sacker"]
folds = [sp["value"] for sp in BR["special"] if sp["kind"] == "fold"]
check(len(ns) == 1 and abs(ns[0] - 14919) < 5, f"branch_cycles_M0.json: the Neimark-Sacker point: {ns}")
check(len(folds) == 1 and abs(folds[0] - 13506) < 5, f"branch_cycles_M0.json: the fold: {folds}")

# Limit cycles and the stability boundary.
m = re.search(r"\| M0 = 15300 Nm \| (0\.1658\d+) \| 6\.03\d \| stable \| (\S+) \|", md)
check(m is not None, "the paper case's limit cycle in the report")
if m:
    near(float(m.group(1)), 0.1658229, 3e-7, "report: the period by shooting")
    near(float(m.group(2)), 0.548, 2e-3, "report: the largest free Floquet multiplier")
m = re.search(r"\| M0 = 17000 Nm \| (0\.0244\d+) \| \S+ \| stable \| (\S+) \|", md)
check(m is not None, "the M0 = 17000 limit cycle in the report")
if m:
    near(float(m.group(1)), 0.0244571, 1e-7, "report: M0 = 17000 period by shooting")
    near(float(m.group(2)), 0.8068, 2e-3, "report: M0 = 17000 largest free multiplier")
m = re.findall(r"^\| M0 \| Nm \| (\d+\.\d+) \|", section(5), re.M)
check(len(m) == 2 and abs(float(m[0]) - 15138.61) < 0.05 and abs(float(m[1]) - 69106.7) < 0.5,
      f"stability boundaries in M0: {m}")

# Machine-readable outputs.
with open(os.path.join(work, "characteristic.json")) as f:
    cj = json.load(f)
# values, not substrings: the paper-rounded k0 and m_R (eqs 3-5) are the paper's,
# the exact ones are those of the exact construction
crow = {r.get("name"): r for r in cj.get("rows", []) if isinstance(r, dict)}
for name, want in (("k0", -66150), ("m_R", 27877)):
    got = crow.get(name, {}).get("paper_rounded")
    check(isinstance(got, (int, float)) and abs(got - want) <= 0.5,
          f"characteristic.json: paper-rounded {name} = {got}, want {want}")
for name, want, tol in (("w_M", 3.235875, 1e-5), ("m_M", 25230.87, 0.05)):
    got = crow.get(name, {}).get("exact")
    check(isinstance(got, (int, float)) and abs(got - want) <= tol,
          f"characteristic.json: exact {name} = {got}, want {want} +- {tol}")
with open(os.path.join(work, "cycle_M0_15300.json")) as f:
    cyc = json.load(f)
per = cyc.get("period")
check(isinstance(per, (int, float)) and abs(per - 0.16582) < 5e-5 and cyc.get("converged") is True,
      f"cycle JSON: the paper case's converged period 0.16582 s (got {per}, "
      f"converged {cyc.get('converged')})")

# Coexisting attractors (paper.ss: sweep ... follow both, basin at 15200 Nm).
with open(os.path.join(work, "follow_M0.csv")) as f:
    frows = {(r["direction"], float(r["M0 [Nm]"])): r for r in csv.DictReader(f)}
check(frows.get(("up", 15100), {}).get("attractor") == "steady" and
      frows.get(("up", 15150), {}).get("attractor") == "irregular",
      "follow_M0.csv: up leaves rolling between 15100 and 15150 (the Hopf point 15138.6)")
dn = frows.get(("down", 14950), {})
check(dn.get("attractor") == "cycle" and abs(float(dn.get("period [s]", "nan")) - 0.0256412) < 2e-6,
      f"follow_M0.csv: down still on the 40 Hz cycle at 14950: {dn}")
check("Just above the Hopf point, where the steady state is unstable, two attractors coexist: at "
      "M0 = 15200 Nm" in md, "the report names the coexisting attractors at 15200")
with open(os.path.join(work, "basin_M0_15200.csv")) as f:
    bcat = {}
    for r in csv.DictReader(f):
        bcat[r["attractor"]] = bcat.get(r["attractor"], 0) + 1
check(set(bcat) == {"cycle", "irregular"} and bcat["cycle"] >= 10 and bcat["irregular"] >= 30,
      f"basin_M0_15200.csv: the 40 Hz cycle and the irregular attractor: {bcat}")

# The onset table over Km has one row per Km (the session's branch row is
# not repeated where branch onset has one at the same Km).
tab = re.search(r"^\| Km \[Nms/rad\] \|.*\n\|[- |]+\n((?:\|.*\n)+)", md, re.M)
check(tab is not None, "the report's onset table over Km")
if tab:
    kms = [float(r.split("|")[1]) for r in tab.group(1).splitlines()]
    check(len(kms) == len(set(kms)) and len(kms) >= 3, f"onset rows, one per Km: {kms}")

# Every caption is whole: it ends with its file name, and its "other
# parameters" are "as in the paper" or NAME = VALUE UNIT items (a caption cut
# by a fixed buffer ended "Km = - (").
caps = re.findall(r"^\*Figure (\d+)\.\*(.*)$", md, re.M)
check(len(caps) >= 13, f"figure captions: {len(caps)}")
item = r"[A-Za-z_0-9]+ = -?[0-9][0-9.e+-]* [^,()]+"
for num, cap in caps:
    check(re.search(r"\(`[^`]+\.(png|svg|pdf)`\)$", cap) is not None,
          f"caption of figure {num} ends with its file: ...{cap[-60:]}")
    m = re.search(r"other parameters: (.*) \(`", cap)
    if m:
        check(re.fullmatch(rf"as in the paper|{item}(, {item})*", m.group(1)) is not None,
              f"caption of figure {num}: other parameters {m.group(1)!r}")
# Every figure the report names exists and is valid.
figs = re.findall(r"!\[Figure (\d+)\]\(([^)]+)\)", md)
check(len(figs) >= 13, f"the report shows the figures: {len(figs)}")
for num, rel in figs:
    path = os.path.join(work, rel)
    check(os.path.exists(path), f"figure {num}: {rel} exists")
    if not os.path.exists(path):
        continue
    data = open(path, "rb").read()
    if rel.endswith(".png"):
        ok = data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
        w, h = struct.unpack(">II", data[16:24]) if ok else (0, 0)
        check(ok and w >= 640 and h >= 480, f"figure {num}: valid PNG {w}x{h}")
    elif rel.endswith(".svg"):
        try:
            root = ET.fromstring(data)
            drawn = sum(1 for e in root.iter() if e.tag.rsplit("}", 1)[-1] in ("path", "use", "image"))
            check(root.tag == "{http://www.w3.org/2000/svg}svg" and drawn >= 10,
                  f"figure {num}: an SVG that draws something ({root.tag}, {drawn} elements)")
        except ET.ParseError as e:
            check(False, f"figure {num}: SVG does not parse: {e}")
html = open(os.path.join(work, "report.html")).read()
check(html.count("data:image/png;base64,") == sum(1 for _, r in figs if r.endswith(".png")),
      "the HTML embeds every PNG figure")
check(html.startswith("<!DOCTYPE html>") and html.rstrip().endswith("</html>"), "complete HTML")
check(not [f for f in os.listdir(work) if f.startswith(".")], "no temporary files left")

# The README's two commands are the ones CI runs.
readme = open(os.path.join(SRC, "README.md")).read().splitlines()
first = [l.strip() for l in readme if l.strip()][:2]
check(first[0].startswith("bash scripts/reproduce") and first[1].startswith("bash scripts/test"),
      f"README's first lines: {first}")
ci = open(os.path.join(SRC, ".ci", "run")).read()
check("exec bash scripts/test" in ci, ".ci/run runs the README's test command")
done("paper")
