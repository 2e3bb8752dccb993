"""fit PARAM... to FILE.csv T SERIES... through the program: the shipped
synthetic record (share/examples/stickslip-measured.csv: the paper case
with kr = 310000 and Km = -10500, noise 0.01/0.01/0.02 rad/s and 200 Nm) is
fitted back from the paper's values within three standard errors over its
first 0.3 s, then, applied, over the whole 0.6 s; the residual RMS of each
series is its noise; plot fit draws it; bad files and words fail with
FILE:LINE: or the word, a non-zero exit, and the session unchanged."""
import os
import re
import tempfile

from sslib import SRC, check, done, eq, ev

CSV = os.path.join(SRC, "share", "examples", "stickslip-measured.csv")
TRUTH = {"kr": 310000.0, "Km": -10500.0}
NOISE = {"w1": 0.01, "w2": 0.01, "wr": 0.02, "Mshaft": 200.0}


def table(out):
    rows = {m.group(1): (float(m.group(2)), float(m.group(3)), float(m.group(4)))
            for m in re.finditer(r"^  (\w+)\s+(\S+)\s+(\S+)\s+(\S+)\s+\S+$", out, re.M)
            if m.group(1) in TRUTH}
    res = {m.group(1): float(m.group(2))
           for m in re.finditer(r"^  (\w+)\s+(\S+)\s+\S+\s+\S+$", out, re.M) if m.group(1) in NOISE}
    return rows, res


rc, out, err = ev(f"fit kr Km to {CSV} t w1 w2 wr Mshaft from 0 to 0.3")
eq((rc, err), (0, ""), "fit runs")
rows, res = table(out)
eq(sorted(rows), sorted(TRUTH), f"both parameters:\n{out}")
for name, (start, fitted, se) in rows.items():
    check(abs(fitted - TRUTH[name]) <= 3 * se, f"{name}: {fitted} +- {se}, truth {TRUTH[name]}")
for name, noise in NOISE.items():
    check(name in res and 0.85 * noise < res[name] < 1.15 * noise,
          f"{name}'s residual RMS {res.get(name)} is its noise {noise}")
check("301 times (t 0 .. 0.3 s) x 4 series, 2 parameters" in out, out)
check("warning" not in out and "NOT converged" not in out, f"a clean fit warns of nothing:\n{out}")
check(re.search(r"sensitivities: variational equations through the stick events;\n"
                r"    central differences of runs \(step 1e-6\) differ by [0-9.]+% \(RMS\)", out), out)
check(all(len(l) <= 80 for l in out.splitlines()[1:]), "fits 80 columns (but the file's name)")
var_rows = rows

# sens fd: the same fit by differences of whole runs, the same values to well
# inside their errors (one integrator for both: the transients')
rc, out, err = ev(f"fit kr Km to {CSV} t w1 w2 wr Mshaft from 0 to 0.3 sens fd")
eq((rc, err), (0, ""), "fit sens fd runs")
rows, res = table(out)
check(re.search(r"sensitivities: central differences of whole runs", out), out)
for name, (start, fitted, se) in rows.items():
    check(abs(fitted - var_rows[name][1]) <= 0.1 * se,
          f"{name}: fd {fitted}, var {var_rows[name][1]} +- {se}")
rc, out, err = ev(f"fit kr Km to {CSV} t w1 w2 wr Mshaft sens exact")
check(rc != 0 and "sens 'exact': accepted var or fd" in err, f"sens exact: {err}")

# the whole record from the paper's values: the window grows in stages (default 3);
# all at once (stages 0) the phase drift over 0.6 s takes the fit elsewhere
rc, out, err = ev(f"fit kr Km to {CSV} t w1 w2 wr Mshaft")
rows, res = table(out)
for name, (start, fitted, se) in rows.items():
    check(abs(fitted - TRUTH[name]) <= 3 * se, f"grown window: {name}: {fitted} +- {se}:\n{out}")
check("the window grown in 4 stages" in out, out)
rc, out, err = ev(f"fit kr Km to {CSV} t w1 w2 wr Mshaft stages 0")
rows, res = table(out)
check(rc == 0 and any(abs(f - TRUTH[n]) > 3 * se for n, (s0, f, se) in rows.items()),
      f"at once the fit ends elsewhere (if it does not any more, stages can go):\n{out}")

# apply, then the whole record from there; plot fit draws measured, fitted, residuals
d = tempfile.mkdtemp()
png = os.path.join(d, "fit.png")
rc, out, err = ev(f"fit kr Km to {CSV} t w1 w2 wr Mshaft from 0 to 0.3 apply; "
                  f"fit kr Km to {CSV} t w1 w2 wr Mshaft; plot fit to {png}; show kr Km")
eq((rc, err), (0, ""), f"apply and refit: {err}")
second = out[out.index("fit of kr Km", 10):]
rows, res = table(second)
for name, (start, fitted, se) in rows.items():
    check(abs(fitted - TRUTH[name]) <= 3 * se, f"whole record: {name}: {fitted} +- {se}")
check("601 times (t 0 .. 0.6 s)" in second, second)
kr = re.search(r"^kr = (\S+)", out, re.M)
check(kr and abs(float(kr.group(1)) - 310000) < 3000, f"applied kr {kr and kr.group(1)}")
check(os.path.getsize(png) > 10000, "plot fit wrote a figure")

# save replays the fit (and its figure): the replay ends with the same kr
ss = os.path.join(d, "session.ss")
rc, out, err = ev(f"fit kr Km to {CSV} t w1 w2 wr Mshaft from 0 to 0.3 apply; plot fit to {png}; "
                  f"save {ss}; show kr")
text = open(ss).read()
check(f"fit kr Km to {CSV} t w1 w2 wr Mshaft from 0 to 0.3 apply" in text and
      f"plot fit to {png}" in text, f"save writes the fit and its figure:\n{text}")
kr1 = re.search(r"^kr = (\S+)", out, re.M)
rc, out, err = ev(f"load {ss}; show kr")
kr2 = re.search(r"^kr = (\S+)", out, re.M)
check(rc == 0 and kr1 and kr2 and kr1.group(1) == kr2.group(1), f"replayed kr {kr2 and kr2.group(1)}")

# without apply nothing changes
rc, out, err = ev(f"fit kr to {CSV} t w1 from 0 to 0.05; show kr")
check(rc == 0 and re.search(r"^kr = 340000 ", out, re.M), f"kr unchanged:\n{out[-300:]}")


def write(name, text):
    p = os.path.join(d, name)
    with open(p, "w") as f:
        f.write(text)
    return p


def refused(cmd, want, what):
    rc, out, err = ev(cmd + "; show kr")
    check(rc != 0 and want in err, f"{what}: {err}")
    check("kr = " not in out, f"{what}: the script stopped at the error")


HEAD = "t [s], w1 [rad/s], Mshaft [Nm]\n"
bad = write("nonnum.csv", HEAD + "0, 3.2, 0\n0.001, 3.2x, 5\n")
refused(f"fit kr to {bad} t w1", f"{bad}:3: '3.2x' in column w1 is not a number", "non-numeric")
miss = write("miss.csv", HEAD + "0, 3.2, 0\n0.001, 3.2\n")
refused(f"fit kr to {miss} t w1", f"{miss}:3: 2 cells where the header names 3", "missing cell")
uns = write("unsorted.csv", HEAD + "0, 3.2, 0\n0.002, 3.2, 0\n0.001, 3.2, 0\n")
refused(f"fit kr to {uns} t w1", f"{uns}:4: time 0.001 s after 0.002 s: the times must increase",
        "unsorted")
few = write("few.csv", HEAD + "0, 3.2, 0\n0.001, 3.2, 0\n")
refused(f"fit kr Km M0 to {few} t w1",
        "2 measured values in the window (2 times), too few for 3 parameters", "too few")
refused(f"fit kr to {CSV} t w1 w3", "unknown series 'w3'", "a series the drive does not have")
refused(f"fit kr to {CSV} t w1 s1", f"{CSV} has no column 's1': its columns are t, w1, w2, wr, "
        "Mshaft", "a series the file does not have")
unit = write("unit.csv", "t [s], w1 [rpm]\n0, 30\n0.001, 30\n0.002, 30\n")
refused(f"fit kr to {unit} t w1", "the column w1 is in [rpm]; the series is in [rad/s]", "unit")
refused(f"fit kr to {CSV} t w1 w2 sigma w1", "sigma needs one column per series: 2 series, 1 column",
        "sigma count")
refused(f"fit law2 to {CSV} t w1", "neither law nor a parameter", "not a parameter")
refused(f"fit method to {CSV} t w1", "'method' cannot be fitted", "a choice")
refused(f"fit kr to {CSV} t w1 from 0 to 0.1 speed 3",
        "unexpected 'speed': accepted sigma, from, start, sens, stages, apply", "unknown option")
# the session is unchanged after a failure at the prompt-like keep-going
rc, out, err = ev(f"set kr 300000; fit kr to {uns} t w1; show kr", "--keep-going")
check(re.search(r"^kr = 300000 ", out, re.M), f"kr kept after a refused fit:\n{out}")
# fit cycle: the paper case's cycle, recorded by the program from 2 to 5 s
# (no noise), fitted for kr and Km from 330000 and -10200: back within three
# standard errors; given directly, the period alone determines Km
cyc = os.path.join(d, "cycle.csv")
rc, out, err = ev(f"run 5; export {cyc} w1 w2")
eq(rc, 0, f"the cycle's record: {err}")
cpng, css = os.path.join(d, "cycle.png"), os.path.join(d, "cycle.ss")
rc, out, err = ev(f"set kr 330000 Km -10200; fit cycle kr Km to {cyc} t w1 w2 from 2 to 5 apply; "
                  f"plot fit to {cpng}; save {css}")
eq((rc, err), (0, ""), "fit cycle runs")
# plot fit draws it (the record, the cycles laid over it, the features' residuals) and
# save replays the fit cycle itself, not only the set lines of its apply
check(os.path.getsize(cpng) > 10000, "plot fit after fit cycle wrote a figure")
check(re.search(r"cycles measured; noise on w1 [0-9.e+-]{1,9} rad/s,", out),
      f"the noise in three digits, not seventeen:\n{out}")
text = open(css).read()
check(f"fit cycle kr Km to {cyc} t w1 w2 from 2 to 5 apply\n" in text and
      text.index("fit cycle") < text.index(f"plot fit to {cpng}"),
      f"save writes the cycle's fit and its figure:\n{text}")
rows, _ = table(out)
for name, want in (("kr", 340000.0), ("Km", -10000.0)):
    check(name in rows and abs(rows[name][1] - want) <= 3 * rows[name][2],
          f"cycle: {name} {rows.get(name)}, truth {want}:\n{out}")
check(re.search(r"^  period\s+0\.16582\d", out, re.M), f"the measured period:\n{out}")
check("sensitivities: the periodic orbit's own (variational equations" in out, out)
check("first cycle differs" not in out and "limit cycle's period" not in out,
      f"a settled record and a start on the record's cycle: no warning\n{out}")
# a record whose period is twice the start's cycle: another cycle, said
rc, out2, err = ev("fit cycle kr period 0.3316")
check("warning: the start limit cycle's period 0.165823 s is about half the measured 0.3316 s"
      in re.sub(r"\s+", " ", out2), f"the start's cycle is not the record's:\n{out2}")
# sens fd: differences of converged cycles
rc, out2, err = ev("set Km -10200; fit cycle Km period 0.1658229 sens fd")
eq((rc, err), (0, ""), "fit cycle sens fd runs")
check("sensitivities: central differences of converged cycles" in out2, out2)
refused(f"fit cycle kr to {cyc} t w1 sens exact", "var or fd", "sens takes var or fd")
rc, out, err = ev("set Km -10200; fit cycle Km period 0.1658229")
m = re.search(r"^  Km\s+\S+\s+(\S+)", out, re.M)
check(rc == 0 and m and abs(float(m.group(1)) + 10000) < 5, f"Km from the period: {out}")
check("no scatter is left" in out, f"one feature, one parameter: said\n{out}")
refused(f"fit cycle kr to {cyc} t w1 from 2 to 2.2", "at least 3 are needed", "too few cycles")
refused("fit cycle kr Km period 0.17", "2 parameters to fit from 1 feature of the cycle",
        "more parameters than features")
refused(f"fit cycle kr to {cyc} t w2", "'w2': the cycle is measured on w1 (and w2)", "w1 first")
done("fit_history")
