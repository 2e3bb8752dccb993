"""Scripts, -e, stdin and options: FILE:LINE: errors, --keep-going, nesting,
self-loading, continuation lines, quoting, exit statuses, SIGPIPE."""
import os
import re
import subprocess
import tempfile

from sslib import run, ev, eq, check, first_line, done, EXE

d = tempfile.mkdtemp()


def write(name, text):
    p = os.path.join(d, name)
    with open(p, "w") as f:
        f.write(text)
    return p


# The first error stops the script with FILE:LINE: and status 1.
write("bad.ss", "echo one\n# a comment\nset M0 15,3\necho after\n")
rc, out, err = run("-q", "bad.ss", cwd=d)
eq(rc, 1, "bad.ss: status")
eq(out, "one\n", "bad.ss: stops at the error")
eq(first_line(err), "bad.ss:3: set: M0: '15,3' is not a number: use a decimal point, not a comma",
   "bad.ss: message")
# --keep-going goes on, and still exits 1.
rc, out, err = run("-q", "--keep-going", "bad.ss", cwd=d)
eq((rc, out), (1, "one\nafter\n"), "bad.ss with --keep-going")
rc, out, err = run("-q", "-k", "bad.ss", "-e", "echo next", cwd=d)
eq((rc, out), (1, "one\nafter\nnext\n"), "-k continues with the next action")
# Without -k the actions after a failing one do not run.
rc, out, err = run("-q", "bad.ss", "-e", "echo next", cwd=d)
eq((rc, out), (1, "one\n"), "no -k: stop after the failing script")

# -e and stdin locations.
rc, out, err = ev("echo a\necho b; sett")
eq(first_line(err), "-e:2: unknown command 'sett': did you mean set? (help lists the commands)", "-e:LINE")
rc, out, err = run("-q", stdin=b"echo a\n\nshow M9\n")
eq((rc, first_line(err)), (1, "<stdin>:3: show: unknown parameter 'M9': did you mean M0? (show params lists them)"),
   "<stdin>:LINE")
rc, out, err = run("-q", "-", stdin=b"show M0\n")
eq((rc, first_line(out)), (0, "M0 = 15300 Nm"), "- reads stdin")
# Piped stdin: no prompt, no banner, no terminal escapes.
rc, out, err = run(stdin=b"echo hi\n")
eq((rc, out, err), (0, "hi\n", ""), "piped stdin runs without prompt or escapes")

# Continuation lines, comments, ; and quotes.
write("cont.ss", "set M0 17000 \\\n    Km -9000   # both\nshow M0 Km ; echo \"a  b\" 'c;d' # e\n"
      "set \\\n  M0 15,3\n")
rc, out, err = run("-q", "cont.ss", cwd=d)
check("M0 = 17000 Nm" in out and "Km = -9000 Nms/rad" in out, f"continued set: {out!r}")
check("a  b c;d\n" in out, f"quotes and ; in quotes: {out!r}")
eq(first_line(err), "cont.ss:4: set: M0: '15,3' is not a number: use a decimal point, not a comma",
   "an error in a continued command names its first line")
# A comment ending in a backslash does not continue.
rc, out, err = ev("echo a # \\\necho b")
eq(out, "a\nb\n", "backslash in a comment")
# File names with spaces, quoted; the CSV holds the run.
rc, out, err = ev("run 0.05; export \"my run.csv\" w1 Mshaft", cwd=d)
eq(rc, 0, f"export to a quoted name ({err})")
with open(os.path.join(d, "my run.csv")) as f:
    rows = f.read().splitlines()
eq(rows[0], "t [s],w1 [rad/s],Mshaft [Nm]", "CSV header: t first, then the series asked for, with units")
eq(len(rows), 52, "CSV rows: header + 51 points of a 0.05 s run at dt = 1 ms")
t0, w10, m0 = rows[1].split(",")
eq((t0, w10, m0), ("0", "3.2", "0"), "first row: t = 0, w1 = v/r = 2/0.625, no twist")
eq(rows[-1].split(",")[0], "0.05", "last row at t = T")
ts = [float(r.split(",")[0]) for r in rows[1:]]
check(all(abs(t - k * 1e-3) < 1e-12 for k, t in enumerate(ts)), "rows on the grid k dt")
check(not [f for f in os.listdir(d) if f.startswith(".")], "no temporary files left")
# Every series when none is named; numbers read back exactly.
rc, out, err = ev("run 0.01; export all.csv", cwd=d)
with open(os.path.join(d, "all.csv")) as f:
    head = f.readline().strip().split(",")
    row = f.readlines()[-1].strip().split(",")
rc, sout, err = ev("show series")
series = [l.split()[0] for l in sout.splitlines()[1:]]
eq([h.split(" [")[0] for h in head], series, "export without series: all of them, in registry order")
units = {l.split()[0]: l.split()[1] for l in sout.splitlines()[1:]}
eq(head, [f"{n} [{units[n]}]" if units[n] != "-" else n for n in series],
   "every header carries its series' unit (none for a pure number)")
# the shortest text that reads back to the same double (Python's repr), or a
# whole number; a value written with too few digits fails
check(all(repr(float(x)) == x or (re.fullmatch(r"-?\d+", x) and float(x) == int(x)) for x in row),
      f"numbers in the shortest exact form: {[x for x in row if repr(float(x)) != x]}")
# A run to T ends with a sample at T, and the grid times read as written
# (issue 11 item 4: dt = 0.1, run 0.3 used to end at 0.2 and print
# 0.30000000000000004).
for T, n, last in [("0.3", 4, "0.3"), ("0.7", 8, "0.7"), ("0.25", 4, "0.25")]:
    rc, out, err = ev(f"set dt 0.1; run {T}; export grid.csv t w1", cwd=d)
    with open(os.path.join(d, "grid.csv")) as f:
        rows = [l.split(",")[0] for l in f.read().splitlines()[1:]]
    eq((rc, len(rows), rows[-1] if rows else None), (0, n, last), f"run {T} with dt 0.1: the grid")
    check(all(len(r) <= 4 for r in rows), f"run {T}: times as written: {rows}")
# A failed export leaves an existing file alone.
before = open(os.path.join(d, "all.csv")).read()
rc, out, err = ev("run 0.01; export all.csv nope", cwd=d)
eq(rc, 1, "export with an unknown series fails")
eq(open(os.path.join(d, "all.csv")).read(), before, "the old file is untouched")
os.mkdir(os.path.join(d, "adir.csv"))
rc, out, err = ev("run 0.01; export adir.csv", cwd=d)
eq(first_line(err), "-e:1: export: cannot write 'adir.csv': it is a directory", "export onto a directory")

# Nested loads, a script that loads itself, and the depth limit.
write("inner.ss", "echo inner\nset M0 1e99\n")
write("outer.ss", "echo outer\nload inner.ss\necho not reached\n")
rc, out, err = run("-q", "outer.ss", cwd=d)
eq((rc, out), (1, "outer\ninner\n"), "nested load stops at the inner error")
eq(err.splitlines()[0], "inner.ss:2: set: M0 = 1e+99 Nm is out of range: accepted [-1e+07, 1e+07]",
   "inner location first")
check("outer.ss:2: load: 'inner.ss' stopped at the error above" in err, f"then the outer: {err!r}")
write("self.ss", "echo self\nload self.ss\n")
rc, out, err = run("-q", "self.ss", cwd=d)
eq((rc, out), (1, "self\n"), "a script that loads itself")
eq(first_line(err), "self.ss:2: load: 'self.ss' is already being loaded: a script cannot load "
   "itself, directly or through other scripts", "self-load message")
write("ping.ss", "load pong.ss\n")
write("pong.ss", "load ping.ss\n")
rc, out, err = run("-q", "ping.ss", cwd=d)
eq(first_line(err), "pong.ss:1: load: 'ping.ss' is already being loaded: a script cannot load "
   "itself, directly or through other scripts", "a loop through two scripts")
for i in range(20):
    write(f"n{i}.ss", f"load n{i + 1}.ss\n")
write("n20.ss", "echo deep\n")
rc, out, err = run("-q", "n0.ss", cwd=d)
eq(rc, 1, "too deep")
eq(first_line(err), "n15.ss:1: load: 'n16.ss': scripts nested deeper than 16 levels (a loop of loads?)",
   "depth limit message")
rc, out, err = run("-q", "n5.ss", cwd=d)
eq((rc, out), (0, "deep\n"), "16 levels are fine")

# quit ends everything with status 0; history quotes words back exactly.
rc, out, err = run("-q", "-e", "echo a; quit; echo b", "-e", "echo c")
eq((rc, out), (0, "a\n"), "quit")
rc, out, err = ev("echo \"a b\" 'c\\\\d' x#y; history")
eq(out.splitlines()[-2:], ['    1  echo "a b" "c\\\\d" "x#y"', "    2  history"], "history quoted back")
line = out.splitlines()[-2].strip().split("  ", 1)[1]
rc, out2, err = ev(line)
eq(out2, out.splitlines()[0] + "\n", "a history line replays to the same words")
rc, out, err = ev("sh M0; ech ok")
eq(out.splitlines()[-1], "ok", "unambiguous prefixes")

# show: values with units, words without; changed values marked.
rc, out, err = ev("set w1_0 rolling friction regularised M0 17000; show w1_0 friction M0")
eq([l for l in out.splitlines() if " = " in l and l[0] != " "], ["w1_0 = rolling", "friction = regularised", "M0 = 17000 Nm"],
   "show NAME lines")
check("group motor; default 15300; accepted [-1e+07, 1e+07]; changed" in out, f"show M0 details: {out!r}")
rc, out, err = ev("set Km -9000; show params motor")
eq(out.splitlines()[1:4], ["  motor:", "     M0    15300  Nm         15300  [-1e+07, 1e+07]",
                           "  *  Km    -9000  Nms/rad   -10000  [-1e+08, 1e+08]"], "show params motor")
eq(out.splitlines()[-1], "1 changed (marked *); show NAME describes one", "count of changed")
rc, out, err = ev("set M0 1; reset; show M0; set M0 2 Km 3; reset Km; show M0 Km")
eq([l for l in out.splitlines() if " = " in l and l[0] != " "], ["M0 = 15300 Nm", "M0 = 2 Nm", "Km = -10000 Nms/rad"], "reset")

# Options and exit statuses.
rc, out, err = run("--help")
check(rc == 0 and "Exit status:" in out and "130" in out, "--help documents the exit codes")
rc, out, err = run("--version")
eq((rc, out.splitlines()[0]), (0, "stickslip 0.1.0"), "--version")
for what in ("  commit    ", "  compiler  gcc ", "  SUNDIALS  ", "  build     stickslip 0.1.0 (git "):
    check(any(l.startswith(what) for l in out.splitlines()), f"--version shows {what.strip()!r}: {out!r}")
VERSION_OUT = out
rc, out, err = run("--frobnicate")
eq((rc, err), (2, "stickslip: unknown option '--frobnicate' (stickslip --help lists them)\n"), "bad option")
rc, out, err = run("-e")
eq(rc, 2, "-e without commands")
rc, out, err = run("/nonexistent.ss")
eq((rc, err), (2, "stickslip: cannot open '/nonexistent.ss': No such file or directory\n"), "missing file")
rc, out, err = run(d)
eq((rc, err), (2, f"stickslip: '{d}' is a directory, not a script\n"), "a directory as script")
rc, out, err = ev("version")
eq(out, VERSION_OUT, "version command: the same as --version (commit, compiler, SUNDIALS, build id)")
# -q: run prints no summary; without it, it does.
rc, out, err = ev("run 0.02")
eq(out, "", "-q run prints nothing")
rc, out, err = run("-e", "run 0.02")
check(out.startswith("run 0.02 s: 21 output points (dt = 0.001 s) in "), f"summary: {out!r}")

# Ctrl-C (SIGINT) while a script runs: the run stops, the script ends, 130.
import signal, time
p = subprocess.Popen([EXE, "-q", "-e", "run 500; echo not reached"],
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=d)
time.sleep(0.5)
p.send_signal(signal.SIGINT)
o, e = p.communicate(timeout=20)
eq(p.returncode, 130, "SIGINT in a script: status 130")
check(b"PARTIAL, stopped at t = " in o and b"not reached" not in o, f"partial run, script ended: {o!r}")
check(e.decode().splitlines()[-1] == "stickslip: interrupted" and b"-e:1: run: interrupted at t = " in e,
      f"SIGINT messages: {e!r}")

# Output piped into head ends quietly (SIGPIPE), with no message.
p = subprocess.run(f"'{EXE}' -e '{'; '.join(['show params'] * 300)}' | head -1", shell=True,
                   capture_output=True)
rc, first, err = ev("show params")
eq((p.stdout.decode(), p.stderr.decode()), (first.splitlines()[0] + "\n", ""), "SIGPIPE into head")
done("test_scripts")
