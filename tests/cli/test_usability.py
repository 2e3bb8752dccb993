"""What a new user hit (issue 11, "Usability a user hit"): each behaviour
as the user meets it, through the program."""
import os
import re
import tempfile

from sslib import run, ev, eq, check, done, EXE

# ---- A failed run keeps the previous good run as the current one ----
rc, out, err = ev("run 2; set maxsteps 1; run 1; stats; reset maxsteps; limitcycle; export a.csv",
                  "--keep-going", cwd=tempfile.mkdtemp())
check("the previous run (run 2, 2001 points) stays the current one" in err,
      f"the failed run says the previous one stays: {err!r}")
check(re.search(r"output points +2001\n", out), f"stats are the 2 s run's: {out!r}")
check("Limit cycle M0=15300" in out, f"limitcycle works on the kept run: {err!r}")
# ...but with no good run before, the partial one is what there is.
rc, out, err = ev("set maxsteps 1; run 1; stats", "--keep-going")
check(re.search(r"partial +yes\n", out), f"without an earlier run the partial is kept: {out!r}")

# ---- Destructive commands need their full name, and reset says what it did ----
rc, out, err = run("-e", "set M0 17000; res; show M0")
eq(rc, 1, "res is refused")
check("'res' is short for reset, which restores parameters to their defaults: type reset in full"
      in err, f"res: {err!r}")
rc, out, err = run("-q", "--keep-going", "-e", "set M0 17000; res; show M0")
check("M0 = 17000 Nm" in out, f"nothing was reset: {out!r}")
rc, out, err = run("-e", "echo a; q; echo b")
check(rc == 1 and "'q' is short for quit, which ends the session: type quit in full" in err,
      f"q is refused: {rc} {err!r}")
rc, out, err = run("-e", "set M0 1 Km 2; reset; set v 3; reset v")
check("reset: every parameter at its default (2 values changed)" in out, f"reset says: {out!r}")
check("reset: v = 2 m/s" in out, f"reset v says: {out!r}")
rc, out, err = run("-e", "echo a; quit; echo b")
eq((rc, out), (0, "a\n"), "quit in full still quits")

# ---- A PNG has a pixel cap, said before anything is drawn ----
d = tempfile.mkdtemp()
rc, out, err = ev("run 0.5; plot time w1 to x.png size 20000x20000", cwd=d)
check(rc == 1 and "size 20000x20000 is 400 million pixels: a PNG is limited to 40 million" in err,
      f"the pixel cap: {err!r}")
check(not os.listdir(d), f"nothing written: {os.listdir(d)}")
rc, out, err = ev("run 0.5; plot time w1 to x.svg size 20000x20000", cwd=d)
eq((rc, err), (0, ""), "a large SVG page is fine")

# ---- A UTF-8 byte-order mark at the start of a script is skipped ----
d = tempfile.mkdtemp()
with open(os.path.join(d, "bom.ss"), "wb") as f:
    f.write(b"\xef\xbb\xbfset M0 17000\nshow M0\n")
rc, out, err = run("-q", "bom.ss", cwd=d)
eq((rc, err), (0, ""), "a script saved with a BOM runs")
check(out.startswith("M0 = 17000 Nm"), f"its first command ran: {out!r}")
rc, out, err = run("-q", "-", stdin=b"\xef\xbb\xbfshow M0\n")
check(rc == 0 and out.startswith("M0 = 15300 Nm"), f"also from stdin: {rc} {err!r}")

# ---- Choices take unique prefixes; an underflowing number is refused ----
rc, out, err = ev("set friction reg; show friction")
check(rc == 0 and out.startswith("friction = regularised"), f"set friction reg: {out!r} {err!r}")
rc, out, err = ev("set friction e; show friction")
check(rc == 0 and out.startswith("friction = exact"), f"set friction e: {out!r} {err!r}")
rc, out, err = ev("set friction x")
check("friction: 'x' is not a choice: accepted exact, regularised" in err, f"a wrong choice: {err!r}")
for v in ("1e-400", "-1e-400", "1e-310"):
    rc, out, err = ev(f"set M0 {v}; show M0")
    check(rc == 1 and f"'{v}' is too small for a double" in err,
          f"set M0 {v} is refused like 1e400: {err!r}")
rc, out, err = ev("set M0 1e400")
check(rc == 1 and "out of the range of a double" in err, f"1e400: {err!r}")
rc, out, err = ev("set M0 0; show M0")
check(rc == 0 and out.startswith("M0 = 0 Nm"), f"0 is fine: {out!r} {err!r}")
rc, out, err = ev("set M0 2.3e-308; show M0")
check(rc == 0 and out.startswith("M0 = 2.3e-308 Nm"), f"the smallest normal range is fine: {err!r}")

# ---- echo writes no terminal escapes and no invalid UTF-8 ----
p = __import__("subprocess").run([EXE, "-q", "-e", 'echo "a\\x1b[2Jb\\x07" "\\xff" "é" "t\\tu"'],
                                 capture_output=True)
eq(p.stdout, b"a\\x1b[2Jb\\x07 \\xff \xc3\xa9 t\tu\n", "echo escapes control bytes and bad UTF-8")
check(b"\x1b" not in p.stdout and b"\xff" not in p.stdout, "no raw ESC or 0xff byte")

# ---- One spelling per unit, the parameter table's ----
d = tempfile.mkdtemp()
rc, out, err = ev("characteristic; equilibria; help characteristic; show Km; report r", cwd=d,
                  timeout=300)
md = open(os.path.join(d, "r.md")).read() if os.path.exists(os.path.join(d, "r.md")) else ""
whole = out + md
check(rc == 0 and md, f"the outputs ({err!r})")
for bad in ("Nm s/rad", "N m s/rad", "N m/rad"):
    check(bad not in whole, f"'{bad}' does not appear: {whole[max(0, whole.find(bad) - 80):whole.find(bad) + 40]!r}")
check(whole.count("Nms/rad") >= 5, "Nms/rad, as in the parameter table, is used")

# ---- -0 prints as 0 ----
rc, out, err = ev("set Km -0 M0 -0.0; show Km; show M0")
check(out.startswith("Km = 0 Nms/rad") and "\nM0 = 0 Nm" in out, f"-0 is 0: {out!r}")
check("-0" not in out, f"no -0 anywhere: {out!r}")

# ---- a word a command does not take: one message for it, the table's usage ----
# (friction said "'x': friction takes only `to FILE.csv|FILE.json`", the
# others "unexpected 'x'; usage: ...")
for cmd, usage in [("friction", "friction [to FILE.csv|FILE.json]"),
                   ("equilibria", "equilibria [to FILE.csv|FILE.json]")]:
    rc, out, err = ev(f"{cmd} x")
    check(rc != 0 and err.startswith(f"-e:1: {cmd}: unexpected 'x'; usage: {usage}\n"),
          f"{cmd} x: {rc} {err!r}")

done("test_usability")
