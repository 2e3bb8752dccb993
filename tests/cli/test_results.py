"""Named results side by side (issue 26), the axes options and plot data:
run/limitcycle ... as NAME, show results, drop, maxresults, compare, export
... of NAME, plot time|phase ... of A B, save's replay of them, xrange/yrange/
grid, plot data."""
import os
import re
import tempfile

import pngimg
from sslib import check, done, eq, ev, refused, run

d = tempfile.mkdtemp()
os.chdir(d)

TWO = "run 2 as base; set Km -8000; run 2 as soft"

# ---- show results: both runs, the parameter in which they differ ------------------
rc, out, err = ev(TWO + "; show results")
eq(rc, 0, f"two named runs ({err})")
check("2 named results (at most 16" in out, f"show results counts them ({out})")
rows = {l.split()[0]: l.split() for l in out.splitlines() if l.startswith("  base") or l.startswith("  soft")}
check("Km" in out and rows.get("base", [""])[-1] == "-10000" and rows.get("soft", [""])[-1] == "-8000",
      f"show results: a Km column, -10000 and -8000 ({out})")
check("M0 [Nm]" not in out, f"show results: no column for a parameter they share ({out})")

# ---- compare: the numbers are the runs' own --------------------------------------
rc, out, err = ev(TWO + "; compare base soft; export - t w1 of base")
eq(rc, 0, f"compare ({err})")
csv = [l for l in out.splitlines() if re.match(r"^[0-9.e+-]+,[0-9.e+-]+$", l)]
t = [float(l.split(",")[0]) for l in csv]
w1 = [float(l.split(",")[1]) for l in csv]
check(len(t) == 2001, f"export - of base: 2001 rows ({len(t)})")
hi = max(w for tt, w in zip(t, w1) if tt >= 1.0)
m = re.search(r"^w1 max\s+rad/s\s+(\S+)\s+(\S+)", out, re.M)
check(m is not None, f"compare lists w1 max ({out})")
if m:
    check(abs(float(m.group(1)) - hi) <= 1e-5 * hi,
          f"compare: base's w1 max over the second half {m.group(1)} = the run's {hi}")
    check(float(m.group(1)) != float(m.group(2)), "compare: soft's w1 max differs")
check("base: Km = -10000 Nms/rad" in out and "soft: Km = -8000 Nms/rad" in out,
      f"compare names the parameters in which they differ ({out[:300]})")

rc, out, err = ev("run 10 as base; run 10 as b2; compare base b2")
m = re.search(r"^period \(wheel 1 sticks\)\s+s\s+(\S+)", out, re.M)
check(m and abs(float(m.group(1)) - 0.165823) < 2e-6,
      f"a 10 s run's period from its stick entries is the limit cycle's 0.165823 s ({m and m.group(1)})")
check(re.search(r"^w1 max\s+rad/s\s+4\.11913\s+4\.11913\s+0\s+0$", out, re.M),
      f"the same run twice: no difference ({out[:400]})")

# ---- export ... of NAME is the run, bit for bit -----------------------------------
rc, a, err = ev("run 2; export - t w1 w2")
rc2, b, err2 = ev("run 2 as base; set Km -8000; run 2; export - t w1 w2 of base")
eq((rc, rc2), (0, 0), f"export of a named run ({err} {err2})")
eq(b, a, "export ... of base: the same CSV as the run exported when it was the last")

# ---- limit cycles by name -------------------------------------------------------
rc, out, err = ev("limitcycle from start as c1; set M0 17000; limitcycle from start as c2; "
                  "compare c1 c2")
eq(rc, 0, f"two named cycles ({err})")
m = re.search(r"^period\s+s\s+(\S+)\s+(\S+)", out, re.M)
check(m and abs(float(m.group(1)) - 0.165823) < 2e-6 and abs(float(m.group(2)) - 0.0244571) < 2e-6,
      f"compare c1 c2: periods 0.165823 and 0.0244571 s ({m and m.groups()})")

# ---- names: refused where they would mislead -------------------------------------
rc, out, err = ev("set maxresults 1; run 0.2 as a; run 0.2 as b")
check(rc == 1 and "1 named results are kept, the most maxresults allows" in err,
      f"maxresults 1: a second name refused ({err})")
rc, out, err = ev("set maxresults 1; run 0.2 as a; run 0.3 as a; show results")
check(rc == 0 and "run 0.3 s" in out, f"the same name replaced within maxresults ({err} {out})")
refused("run 0.2 as x; limitcycle from start as x", "'x' names a run already", what="a name of another kind refused")
refused("run 0.2 as to", "is a word of the commands", what="a keyword as a name refused")
rc, out, err = ev(TWO + "; drop base; compare base soft")
check(rc == 1 and "no result named 'base'" in err and "soft" in err,
      f"dropped: gone, and the message names what is kept ({err})")
rc, out, err = ev("run 0.5 as a; drop a; show run")
check(rc == 0 and "run 0.5 s" in out, f"drop keeps the session's last run ({err})")
rc, out, err = ev("set maxresults 0")
check(rc == 1 and "maxresults = 0: expected a whole number from 1 to 1000" in err,
      f"maxresults 0 refused ({err})")
# a row of the settings' table, as display and pager: show settings, show and help name it
rc, out, err = ev("set maxresults 3; show settings; show maxresults; help maxresults")
check(rc == 0 and re.search(r"^  maxresults\s+3\s+16\s+1 \.\. 1000$", out, re.M)
      and "maxresults = 3\n  how many results may be kept under names" in out
      and "(a setting of the session, now 3); set maxresults VALUE changes it" in out,
      f"maxresults in show settings, show and help ({err} {out})")
rc, out, err = ev("run 0.2 as a; run 0.2 as b; set maxresults 1")
check(rc == 1 and "maxresults 1: 2 named results are kept; drop some first" in err,
      f"maxresults below the names kept refused ({err})")
rc, out, err = ev("drive load paper-damped; set maxresults 3 pager off; show maxresults")
check(rc == 0 and "maxresults = 3\n" in out, f"the settings with a description loaded ({err})")
rc, out, err = ev("set maxresults 2 M0 1e99; show maxresults", "-k")
check(rc == 1 and "M0" in err and "maxresults = 16\n" in out,
      f"a bad pair after it: nothing is set, maxresults neither ({err} {out})")

# every named cycle is replayed, more than the 8 labelled ones the session keeps
cmds = "; ".join(f"set M0 {15300 + 100 * k}; limitcycle from start as c{k}" for k in range(10))
rc, out, err = ev(cmds + "; save many.ss; show results")
with open("many.ss") as f:
    saved = f.read()
eq([k for k in range(10) if f"limitcycle from start as c{k}\n" in saved], list(range(10)),
   f"save replays all 10 named cycles ({err})")
check("10 named results" in out, f"show results counts 10 ({out[:200]})")

# ---- plot ... of A B: each run in its colour -------------------------------------
BLUE, VERM = (0, 114, 178), (213, 94, 0)


def has(img, rgb):
    w, h, rows = img
    return any(r[3 * x:3 * x + 3] == bytes(rgb) for r in rows for x in range(0, w, 1))


rc, out, err = ev(TWO + "; plot time w1 of base soft to two.png size 600x400; "
                  "plot time w1 of base to one.png size 600x400; "
                  "plot phase w1 twist of base soft to ph.png size 600x400; plot list")
eq(rc, 0, f"plot ... of ({err})")
two, one = pngimg.read("two.png"), pngimg.read("one.png")
check(has(two, BLUE) and has(two, VERM), "plot time of base soft: base blue, soft vermillion")
check(has(one, BLUE) and not has(one, VERM), "plot time of base: blue only")
check("blue base: Km = -10000 Nms/rad; vermillion soft: Km = -8000 Nms/rad" in out,
      f"the caption names each run's colour and parameters ({out})")
ph = pngimg.read("ph.png")
check(has(ph, BLUE) and has(ph, VERM), "plot phase of base soft: both colours")
rc, out, err = ev(TWO + "; plot time w1 of base soft to two.png; save s.ss; drop soft; save s2.ss")
with open("s2.ss") as f:
    saved = f.read()
# soft, dropped, is replayed for the figure made from it, then dropped again
check("drop soft\n" in saved and
      saved.index("plot time w1 of base soft to two.png") < saved.index("drop soft\n"),
      f"save: a dropped result replayed for its figure, then dropped ({saved})")
rc, out, err = ev("load s2.ss; show results")
check(rc == 0 and "1 named result" in out and " soft " not in out,
      f"the saved session holds what this one did: base, not soft ({out} {err})")
with open("s.ss") as f:
    saved = f.read()
check(saved.index("run 2 as base") < saved.index("run 2 as soft") <
      saved.index("plot time w1 of base soft to two.png"),
      f"save: the named runs, then the figure drawn from them ({saved})")
rc0, cmp0, _ = ev(TWO + "; compare base soft")
rc1, cmp1, err1 = ev("load s.ss; compare base soft")
eq((rc1, cmp1), (0, cmp0), f"the saved session compares the same ({err1})")
refused("run 0.2 as a; plot time w1 of a nosuch to x.png", "no result named 'nosuch'", what="an unknown name refused")

# ---- axes options ----------------------------------------------------------------
rc, out, err = ev("run 1; plot time w1 to a.png size 600x400; plot time w1 to b.png size 600x400 "
                  "grid on; plot time w1 to c.png size 600x400 xrange 0.2 0.5 yrange 3 4.5; "
                  "plot list")
eq(rc, 0, f"axes options ({err})")
with open("a.png", "rb") as fa, open("b.png", "rb") as fb, open("c.png", "rb") as fc:
    A, B, C = fa.read(), fb.read(), fc.read()
check(A == B, "grid on (the default) leaves the figure byte for byte")
check(A != C, "xrange and yrange change it")
check("shown x from 0.2 to 0.5, y from 3 to 4.5" in out, f"the caption says what is shown ({out})")
refused("run 0.2; plot time w1 to a.png yrange 1 2 yrange 3 4", "yrange given 2 times: this figure has 1 panel", what="")
refused("run 0.2; plot time w1 to a.png xrange 2 1", "LO must be below HI", what="xrange 2 1 refused")
refused("run 0.2; plot time w1 to a.png legend middle", "legend 'middle': accepted auto, none, outside, ne, nw, se or sw", what="")

rc, out, err = ev("run 1; plot time Mshaft to l.png size 600x400 log y; plot list")
check(rc == 0 and "log y axis (values <= 0 left out)" in out, f"log y ({err} {out[-300:]})")
rc, out, err = ev("plot characteristic to l.png log x")
check(rc == 1 and "log x: a log x axis would bend this figure's straight lines" in err,
      f"log x refused where it would mislead ({err})")
refused("run 1; plot time w1 to l.png log y yrange 0 5", "need 0 < lo < hi", what="a log axis' range from 0 refused")

# ---- plot data ---------------------------------------------------------------------
with open("m.csv", "w") as f:
    f.write("# measured\nt [s],w1 [rad/s]\n0.1,3.3\n0.2,3.6\n0.3,3.9\n")
with open("bad.csv", "w") as f:
    f.write("t,w1\n0.1,3.3\n0.2,abc\n")
rc, out, err = ev("plot data m.csv t w1 to d.png size 600x400; run 0.5; "
                  "plot data m.csv t w1 over time to e.png size 600x400; plot list")
eq(rc, 0, f"plot data ({err})")
check("Data of m.csv: w1 (rad/s) against t (s), 3 rows" in out, f"caption of the data ({out})")
check("over it, the data of m.csv" in out, f"caption over the run ({out})")
refused("plot data m.csv t w3 to d.png", "m.csv:2: no column 'w3': the header names t, w1", what="")
refused("plot data bad.csv t w1 to d.png", "bad.csv:3: 'abc' in column w1 is not a number", what="")
refused("plot data m.csv t zz over time to d.png", "unknown series 'zz'", what="over time: the columns name series")

# ---- sweeps and branches by name ------------------------------------------------
rc, out, err = ev("sweep M0 14000 20000 13 as a; set Km -8000; sweep M0 14000 20000 13 as b; "
                  "compare a b; plot sweep of a b to sw.png size 600x400; plot list")
eq(rc, 0, f"named sweeps ({err})")
m = re.search(r"^boundary 1 M0\s+Nm\s+(\S+)\s+(\S+)", out, re.M)
check(m and abs(float(m.group(1)) - 15138.6) < 0.1 and abs(float(m.group(2)) - 14875.6) < 0.1,
      f"compare a b: the boundaries 15138.6 (Km -10000) and 14875.6 Nm (Km -8000) "
      f"({m and m.groups()})")
img = pngimg.read("sw.png")
check(has(img, BLUE) and has(img, VERM), "plot sweep of a b: a blue, b vermillion")
check("blue a: Km = -10000 Nms/rad; vermillion b: Km = -8000 Nms/rad" in out, f"({out[-400:]})")
rc, out, err = ev("sweep M0 14000 20000 5 as a; sweep Km -12000 -8000 5 as b; plot sweep of a b "
                  "to x.png")
check(rc == 1 and "side by side they sweep one parameter" in err, f"({err})")
rc, out, err = ev("run 3; limitcycle; branch cycle M0 15600 points 6 as a; set Km -8000; run 3; "
                  "limitcycle; branch cycle M0 15600 points 6 as b; show results; "
                  "plot branch of a b to br.png size 600x400")
eq(rc, 0, f"named branches ({err})")
check(re.search(r"^  a\s+branch-cycle\s+cycles in M0 from M0=15300, 6 points", out, re.M),
      f"show results lists the branch ({out[-600:]})")
img = pngimg.read("br.png")
check(has(img, BLUE) and has(img, VERM), "plot branch of a b: both colours")

# ---- fatigue lives side by side ---------------------------------------------------
rc, out, err = ev("run 3; limitcycle; fatigue as f1; set Km -8000; run 3; limitcycle; "
                  "fatigue as f2; compare f1 f2")
eq(rc, 0, f"named fatigue counts ({err})")
m = re.search(r"^fatigue life\s+h\s+(\S+)\s+(\S+)", out, re.M)
life = re.findall(r"life:\s+(\S+) h", out)
check(m and len(life) == 2 and abs(float(m.group(1)) - float(life[0])) < 1e-3 * float(life[0])
      and abs(float(m.group(2)) - float(life[1])) < 1e-3 * float(life[1]),
      f"compare f1 f2: the lives fatigue printed ({life}, {m and m.groups()})")
check(m and abs(float(m.group(1)) - 8569) < 1, f"the paper's cycle: 8569 h ({m and m.group(1)})")

done("test_results")
