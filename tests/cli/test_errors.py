"""Every kind of bad input gets its exact message, and the state is unchanged
afterwards (the value shown after a failed set is the old one)."""
import os
import re
import subprocess
import tempfile

from sslib import EXE, ev, eq, check, first_line, done

# (commands, expected first line of stderr)
CASES = [
    ("sett M0 1", "-e:1: unknown command 'sett': did you mean set? (help lists the commands)"),
    ("frobnicate", "-e:1: unknown command 'frobnicate' (help lists the commands)"),
    ("e", "-e:1: ambiguous command 'e': it could be echo, equilibria, events, exit, export"),
    ("plot time w1 to a.png", "-e:1: plot: no run yet: use run T first (e.g. run 10)"),
    ("M0 = 17000", "-e:1: 'M0' is a parameter, not a command: did you mean set M0 17000?"),
    ("Km -9000", "-e:1: 'Km' is a parameter, not a command: did you mean set Km -9000?"),
    ("set m0 1", "-e:1: set: unknown parameter 'm0': did you mean M0? (show params lists them)"),
    ("set M0 17000 Kmm 1", "-e:1: set: unknown parameter 'Kmm': did you mean Km? (show params lists them)"),
    ("set zzzz 1", "-e:1: set: unknown parameter 'zzzz' (show params lists them)"),
    ("set", "-e:1: set: missing NAME VALUE; usage: set NAME VALUE [NAME VALUE...]"),
    ("set M0", "-e:1: set: missing value for M0; usage: set NAME VALUE [NAME VALUE...]"),
    ("set M0 15,3", "-e:1: set: M0: '15,3' is not a number: use a decimal point, not a comma"),
    ("set M0 1e999", "-e:1: set: M0: '1e999' is out of the range of a double (about 1e308)"),
    ("set M0 nan", "-e:1: set: M0: 'nan' is not a number: expected decimal notation such as 15300, -1e4 or 0.5"),
    ("set M0 inf", "-e:1: set: M0: 'inf' is not a number: expected decimal notation such as 15300, -1e4 or 0.5"),
    ("set M0 0x", "-e:1: set: M0: '0x' is not a number: expected decimal notation such as 15300, -1e4 or 0.5"),
    ("set M0 ''", "-e:1: set: M0: empty value: expected a number such as 15300 or 1.5e-3"),
    ("set M0 1e9", "-e:1: set: M0 = 1e+09 Nm is out of range: accepted [-1e+07, 1e+07]"),
    ("set M0 17000 Q -1", "-e:1: set: Q = -1 N is out of range: accepted (0, 1e+08]"),
    ("set friction sticky", "-e:1: set: friction: 'sticky' is not a choice: accepted exact, regularised"),
    ("set maxsteps 2.5", "-e:1: set: maxsteps = 2.5: an integer is expected"),
    ("show M00", "-e:1: show: unknown parameter 'M00': did you mean M0? (show params lists them)"),
    ("show params motorr", "-e:1: show: unknown group 'motorr': accepted vehicle, motor, friction, control, initial, solver"),
    ("show series w3", "-e:1: show: unknown series 'w3': did you mean w1? (show series lists them)"),
    ("reset M1", "-e:1: reset: unknown parameter 'M1': did you mean M0? (show params lists them)"),
    ("run", "-e:1: run: missing end time T (s); usage: run T [stop T1] [as NAME]"),
    ("run 1 2", "-e:1: run: unexpected '2': accepted stop, as; usage: run T [stop T1] [as NAME]"),
    ("run 15,3", "-e:1: run: end time T: '15,3' is not a number: use a decimal point, not a comma"),
    ("run -1", "-e:1: run: end time T = -1 s: expected a positive number of seconds"),
    ("run 0", "-e:1: run: end time T = 0 s: expected a positive number of seconds"),
    ("stats", "-e:1: stats: no run yet: use run T first (e.g. run 10)"),
    ("events", "-e:1: events: no run yet: use run T first (e.g. run 10)"),
    ("events -1", "-e:1: events: N = -1: expected a whole number >= 0"),
    ("export", "-e:1: export: missing file name FILE.csv; usage: export FILE.csv [SERIES...] [of NAME]"),
    ("export out.csv", "-e:1: export: no run yet: use run T first (e.g. run 10)"),
    ("export w1", "-e:1: export: 'w1' is a series, not a file name: the file comes first; usage: export FILE.csv [SERIES...] [of NAME]"),
    ("export out.txt", "-e:1: export: 'out.txt' does not end in .csv; usage: export FILE.csv [SERIES...] [of NAME]"),
    ("export out.csv w9", "-e:1: export: unknown series 'w9': did you mean w1? (show series lists them)"),
    ("run 0.01; export /nonexistent/dir/out.csv", "-e:1: export: cannot write '/nonexistent/dir/out.csv': No such file or directory"),
    ("load /nonexistent.ss", "-e:1: load: cannot open '/nonexistent.ss': No such file or directory"),
    ("load", "-e:1: load: missing script FILE; usage: load FILE"),
    ("save", "-e:1: save: missing file name FILE; usage: save FILE"),
    ("save /nonexistent/dir/s.ss", "-e:1: save: cannot write '/nonexistent/dir/s.ss': No such file or directory"),
    ("help nothing", "-e:1: help: no help on 'nothing' (help lists the commands)"),
    ("help sho", "usage: show [params [GROUP] | series [NAME...] | run | settings | results |"),
    ("help sav", "usage: save FILE"),
    ("quit now", "-e:1: quit: unexpected argument 'now'; usage: quit"),
    ("history x", "-e:1: history: N: 'x' is not a number: expected decimal notation such as 15300, -1e4 or 0.5"),
    ("version 2", "-e:1: version: unexpected argument '2'; usage: version"),
    ('echo "abc', "-e:1: unterminated double quote"),
    ("echo 'abc", "-e:1: unterminated single quote"),
    ('echo "a"b', "-e:1: a closing quote must be followed by a space, ';' or the end of the line"),
    ('echo ab"c"', "-e:1: unexpected quote inside a word: quote the whole word, e.g. \"a b\""),
    ('echo "\\q"', "-e:1: unknown escape \\q in double quotes: accepted \\\" \\\\ \\n \\t \\r \\xHH"),
    ('echo "\\x00"', "-e:1: \\x00 (a NUL byte) is not allowed"),
    ("echo \x01", "-e:1: the line contains the control character 0x01 at column 6: refused"),
    ("echo \x1b[31m", "-e:1: the line contains the control character 0x1b at column 6: refused"),
    ("echo \udcff\udcfe", "-e:1: the line is not valid UTF-8 (byte 0xff at column 6): refused"),
    ("echo " + "x" * 5000, "-e:1: line too long (5005 bytes; the limit is 4096): refused"),
]

for cmds, want in CASES:
    # Each bad command is preceded by a good set and followed by a show:
    # the value must survive, and the script must stop (exit status 1).
    rc, out, err = ev(cmds)
    if want.startswith("usage:"):
        eq(rc, 0, f"{cmds!r}: status")
        eq(first_line(out), want, f"{cmds!r}: output")
        continue
    eq(rc, 1, f"{cmds!r}: exit status")
    eq(first_line(err), want, f"{cmds[:60]!r}: message")
    # State unchanged: a second invocation with keep-going shows M0 after it.
    rc, out, err = ev("set M0 12345\n" + cmds + "\nshow M0", "--keep-going")
    check("M0 = 12345 Nm" in out, f"{cmds[:60]!r}: M0 kept after the error (got {out!r})")
    eq(rc, 1, f"{cmds!r}: --keep-going still exits 1")

# Issue 11 item 7: an endless line (no newline ever) is refused once it passes
# the limit, instead of being read for ever: from a loaded file, from stdin,
# and with --keep-going too (the rest of such a stream is no command).
for args, stdin, where in ((("-q", "-e", "load /dev/zero"), None, "/dev/zero:1: "),
                           (("-q", "-"), "zero", "<stdin>:1: "),
                           (("-q", "-k", "-"), "zero", "<stdin>:1: ")):
    try:
        with open("/dev/zero", "rb") as z:
            p = subprocess.run([EXE, *args], stdin=z if stdin else subprocess.DEVNULL,
                               capture_output=True, timeout=30)
        e = p.stderr.decode("utf-8", "replace")
        eq(p.returncode, 1, f"{args}: exit status")
        check(e.startswith(where + "line longer than 1048576 bytes without an end (the limit is 4096)")
              and "the rest of" in e, f"{args}: message {e[:300]!r}")
    except subprocess.TimeoutExpired:
        check(False, f"{args}: still reading /dev/zero after 30 s")

# Issue 16: the groups an unknown group's message lists are the parameter
# table's, control among them, and show params accepts each of them.
rc, out, err = ev("show params motorr")
groups = first_line(err).split("accepted ", 1)[-1].split(", ")
check("control" in groups, f"control among the groups listed: {groups}")
for g in groups:
    rc, out, err = ev("show params " + g)
    eq(rc, 0, f"show params {g}: exit status")
    check(f"  {g}:" in out and "changed (marked *)" in out, f"show params {g}: {out!r}")
rc, out, err = ev("show params control")
check("ctl_kp" in out and "M0" not in out, f"show params control lists its own: {out!r}")

# The caret points at the offending word.
rc, out, err = ev("set M0 17000 Km 15,3")
eq(err.splitlines()[1:], ["  set M0 17000 Km 15,3", "                  ^"], "caret under 15,3")

rc, out, err = ev("frobnicate")
eq(len(err.splitlines()), 1, "no caret under the first word of a line")

# A failed set with several pairs changes nothing, not even the good pairs.
rc, out, err = ev("set M0 17000 Km -9000\nset M0 16000 Km 1e99\nshow M0 Km", "-k")
check("M0 = 17000 Nm" in out and "Km = -9000 Nms/rad" in out, f"partial set applied: {out!r}")

# Values are checked, and a bad run keeps the previous run.
rc, out, err = ev("run 0.02\nrun -5\nstats", "-k")
check(re.search(r"^end time asked \[s\] +0\.02$", out, re.M) is not None and
      re.search(r"^end time reached \[s\] +0\.02$", out, re.M) is not None,
      f"previous run kept: {out!r}")
check("output points" in out and "21" in out.split("output points")[1].split("\n")[0],
      f"21 points of the 0.02 s run: {out!r}")

# A solver failure (here the chattering guard) reports time and cause; the
# part computed is kept, marked partial, and the session goes on.
rc, out, err = ev("set chat_n 2 chat_window 1; run 1\nstats\nsave fail.ss\nshow M0", "-k",
                  cwd=tempfile.gettempdir())
l = first_line(err)
check(l.startswith("-e:1: run: chattering: wheel ") and " up to t = " in l
      and l.endswith("points computed are kept, marked partial"), f"solver failure: {l!r}")
check(re.search(r"\npartial +yes\n", out) and "M0 = 15300 Nm" in out, f"stats after it: {out!r}")
saved = open(os.path.join(tempfile.gettempdir(), "fail.ss")).read()
check("\n# run 1   (not replayed: it failed: chattering" in saved, f"save comments it out: {saved}")

# NUL bytes in a script (binary garbage) are refused, never a crash.
import os, tempfile
d = tempfile.mkdtemp()
p = os.path.join(d, "bin.ss")
with open(p, "wb") as f:
    f.write(b"set M0 1\x00\xff\xfe\nshow M0\n")
from sslib import run
rc, out, err = run("-q", p)
eq(rc, 1, "binary script: status")
eq(first_line(err), f"{p}:1: the line contains a NUL byte at column 9 (a binary file?): refused",
   "binary script: message")
with open(p, "wb") as f:
    f.write(os.urandom(20000))
rc, out, err = run("-q", "-k", p)
check(rc == 1 and "Traceback" not in err and rc >= 0, f"random bytes: status {rc}")

done("test_errors")
