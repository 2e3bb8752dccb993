"""Issue 11 item 3: the report's text and verdicts come from the session's own
numbers.  Away from the paper's case (here Q and kr changed, or v changed) no
sentence quotes the paper case's numbers as if they were this session's, and
every verdict follows from what this session computed."""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "cli"))
from sslib import EXE, check, done  # noqa: E402


def report(cmds, name):
    work = tempfile.mkdtemp()
    p = subprocess.run([EXE, "-q", "-e", f"{cmds}; report {name}"], cwd=work, capture_output=True,
                       timeout=600, env=dict(os.environ, XDG_STATE_HOME=work))
    check(p.returncode == 0, f"{cmds}: report exit {p.returncode}: {p.stderr.decode()[-800:]}")
    path = os.path.join(work, name + ".md")
    return open(path).read() if os.path.exists(path) else ""


def rows(md, sec):
    m = re.search(rf"^## {sec}\..*?(?=^## {sec + 1}\.|\Z)", md, re.M | re.S)
    out = {}
    for line in (m.group(0) if m else "").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 4 and line.startswith("|"):
            out[cells[0]] = cells
    return out


# Q 60000, kr 5e5: the construction scales with r Q, so the paper case's
# numbers (25210, 22435, -49441, -73792, -66150, 15275, -9931) are not this
# session's; the peak wheel rate is 3.86 rad/s, 12% below 4.4.
md = report("set Q 60000 kr 5e5", "rq")
c2 = rows(md, 2)
why = " ".join(r[-1] for r in c2.values())
for n in ("25210", "22435", "22433", "-49441", "-73792", "-66150", "15275", "-9931", "the 6%"):
    check(n not in why, f"Q 60000: the 'why they differ' column quotes the paper case's {n}: {why}")
k0 = c2.get("k0")
check(k0 is not None and re.search(r"rounding moves k0 by \+10\.3% \(-53994 -> -48425\)", k0[-1]),
      f"Q 60000: the k0 row's reason from this session's construction: {k0}")
c3 = rows(md, 3)
v4 = c3.get("4", [""])[-1]
peak = re.search(r"peak of w1 on the limit cycle: (\S+) rad/s", c3.get("4", ["", "", ""])[2])
check(peak is not None, "Q 60000: claim 4 gives the peak")
if peak:
    rel = 100 * abs(float(peak.group(1)) - 4.4) / 4.4
    check(v4.startswith(f"differs by {rel:.0f}%"), f"Q 60000: claim 4's verdict from {rel:.1f}%: {v4}")
check("6%" not in v4 and "4.37" not in v4, f"Q 60000: claim 4 quotes the paper case: {v4}")

# v 5: zero slip at v/r = 8 rad/s, not 3.2: claim 1 differs; the peak is far above 4.4
md = report("set v 5", "rv")
c3 = rows(md, 3)
v1 = c3.get("1", [""])[-1]
check(v1.startswith("differs") and "8 rad/s" in v1, f"v 5: claim 1 (zero slip at 3.2 rad/s): {v1}")
v4 = c3.get("4", [""])[-1]
check(v4.startswith("differs by 103%"), f"v 5: claim 4's verdict: {v4}")
# Issue 16: the parameter table lists the parameters of the friction law in
# use and the controller's gains only with a controller; without a cycle the
# claims say "no cycle" (the report printed "+nan%" and "nan%").
def params(md):
    return set(k.rstrip(" *") for k in rows(md, 1) if k not in ("name", "---"))


NAN = re.compile(r"(?<![A-Za-z])nan(?![A-Za-z])", re.I)
paper_law = {"tau0", "a", "b", "c", "alpha", "beta", "delta"}
polach = {"pol_mu0", "pol_A", "pol_B", "pol_kA", "pol_kS", "pol_C", "pol_a", "pol_b"}
gains = {"ctl_sref", "ctl_kp", "ctl_ki", "ctl_T"}
P = params(md)  # v 5, the paper's law, no controller
check(paper_law <= P and not P & (polach | gains) and {"M0", "law", "control", "rtol"} <= P,
      f"v 5: the paper's law's parameters, no Polach, no controller gains: {sorted(P)}")

md = report("set friction polach", "rpol")
P = params(md)
check(polach <= P and not P & (paper_law | gains) and {"law", "control", "eps"} <= P,
      f"polach: Polach's parameters only: {sorted(P)}")
check(not NAN.search(md), f"polach: no nan in the report: {NAN.findall(md)}")
c3 = rows(md, 3)
check("no cycle" in c3.get("4", ["", "", ""])[2] and "no cycle" in c3.get("7", ["", "", ""])[2],
      f"polach: claims 4 and 7 say there is no cycle: {c3.get('4')} {c3.get('7')}")
check(c3.get("7", [""])[-1].startswith("not checked"), f"polach: claim 7's verdict: {c3.get('7')}")
peak = rows(md, 2).get("peak wheel rate, M0 = 15300 Nm", [""])
check(peak[-1].startswith("no cycle"), f"polach: the peak wheel rate row: {peak}")

# Issue 25 item 5: Polach's wet law has no stuck mode (tau(0+) = 0): claims 1
# to 3 say so instead of counting "every one of the 0 and 0 stick entries"
# and "a wheel that sticks stays at v/r", claim 2's verdict follows its own
# evidence, and section 7 names the integrator that ran.
for method, want, unwanted in [("radau", "the transients by the Radau IIA method", "CVODE, BDF,"),
                               ("bdf", "the transients by SUNDIALS CVODE's BDF", "Radau IIA method")]:
    md = report(f"set friction polach wet; set method {method}", "rpolw")
    c3 = rows(md, 3)
    ev1, v1 = (c3.get("1", ["", "", "", ""]) + [""] * 4)[2:4]
    check("every one of the 0" not in ev1 and "no stuck mode" in ev1, f"polach wet: claim 1's evidence: {ev1}")
    check("stuck mode holds it" not in v1, f"polach wet: claim 1's verdict: {v1}")
    ev2, v2 = (c3.get("2", ["", "", "", ""]) + [""] * 4)[2:4]
    lows = [float(x) for x in re.findall(r"lowest(?: wheel rate)? ([0-9.]+) rad/s", ev2)]
    passes = [int(x) for x in re.findall(r"(\d+) passages", ev2)]
    check(len(lows) == 2 and len(passes) == 2, f"polach wet: claim 2's evidence: {ev2}")
    if len(lows) == 2 and len(passes) == 2:
        below = [lo < 3.2 - 1e-6 or n > 0 for lo, n in zip(lows, passes)]
        want2 = ("confirmed" if all(below) else "not confirmed" if not any(below)
                 else "not for M0 = 15300" if below[1] else "yes for M0 = 15300")
        check(v2.startswith(want2), f"polach wet: claim 2's verdict {v2!r} from its evidence {ev2!r}")
    check("a wheel that sticks" not in md and "the stuck wheel is held" not in md,
          "polach wet: no sentence about a stuck wheel")
    check(c3.get("3", [""])[-1].startswith("does not apply"), f"polach wet: claim 3: {c3.get('3')}")
    sec7 = md[md.find("## 7."):]
    check(want in sec7 and unwanted not in sec7, f"polach wet, method {method}: the integrators in section 7")

# The paper's law: its section 7 names the method that ran as well.
md = report("set M0 15300; set method bdf", "rbdf")
sec7 = md[md.find("## 7."):]
check("stuck mode per wheel (the transients by SUNDIALS CVODE's BDF" in sec7 and "Radau" not in sec7,
      "method bdf: section 7 says CVODE's BDF")

md = report("set control slip", "rctl")
P = params(md)
check(paper_law <= P and gains <= P and not P & polach, f"control slip: its gains listed: {sorted(P)}")
check(not NAN.search(md), f"control slip: no nan in the report: {NAN.findall(md)}")
done("report_other")
