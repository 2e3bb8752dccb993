"""Every command has help: iterate over the `help` listing and ask each."""
from sslib import ev, eq, check, done

rc, out, err = ev("help")
eq(rc, 0, "help: status")
names = []
for line in out.splitlines():
    if line.startswith("  ") and line[2] != " " and line.strip():
        names.append(line.split()[0])
check(len(names) >= 15, f"help lists {len(names)} commands: {names}")
for want in ["set", "show", "reset", "run", "stats", "events", "export", "help", "quit",
             "exit", "load", "save", "history", "echo", "version"]:
    check(want in names, f"help lists {want}")
for n in names:
    rc, text, err = ev("help " + n)
    eq(rc, 0, f"help {n}: status ({err})")
    lines = text.splitlines()
    check(len(lines) >= 4, f"help {n}: at least usage, summary, text and example")
    check(lines and lines[0].startswith("usage: " + n), f"help {n}: starts with its usage: {lines[:1]}")
    check("Example:" in text, f"help {n}: has an example")
    # The example is a valid command line (its first word is a command).
    ex = text.split("Example:\n", 1)[-1].splitlines()[0].strip().split("#")[0]
    rc, o, e = ev("help " + ex.split()[0])
    eq(rc, 0, f"help {n}: example {ex!r} names a command")
# Every example in the help texts runs without an error (after a short run,
# in a scratch directory where share/ points at the examples).
import os, tempfile
from sslib import run, SRC
scratch = tempfile.mkdtemp()
os.symlink(os.path.join(os.path.abspath(SRC), "share"), os.path.join(scratch, "share"))
for n in names:
    rc, text, err = ev("help " + n)
    for ex in text.split("Example:\n", 1)[-1].splitlines():
        ex = ex.strip()
        if not ex:
            continue
        ex = ex.replace("run 10", "run 0.1")  # keep the suite fast
        rc, o, e = run("-q", "-e", "run 0.05", "-e", ex, cwd=scratch)
        eq((rc, e), (0, ""), f"help {n}: the example {ex!r} runs")

# Help on a parameter, a series, the syntax, and the families listed.
rc, out, err = ev("help M0")
eq(out, "M0 [Nm]: motor torque at the rolling rotor speed u v/r (group motor, default 15300); set M0 VALUE changes it\n", "help M0")
rc, out, err = ev("help w1")
eq(out, "w1 [rad/s]: angular velocity of wheel 1 (a series: export and plot take it)\n", "help w1")
rc, out, err = ev("help syntax")
check(rc == 0 and "`;` separates commands" in out, "help syntax")
rc, out, err = ev("help")
for fam in ("Session:", "Parameters:", "Transients:", "Analysis:", "Figures:", "Reports:"):
    check(fam in out, f"help lists the family {fam}")
check("Not in this build" not in out, "no command is missing from the build")
# An exact parameter or series name wins over a command's prefix; a prefix
# that names nothing exactly still finds the command.
rc, out, err = ev("help v")
check(out.startswith("v [m/s]: forward speed"), f"help v is the parameter v: {out!r}")
rc, out, err = ev("help c")
check(out.startswith("c ["), f"help c is the parameter c: {out!r}")
rc, out, err = ev("help ver")
check(out.startswith("usage: version"), f"help ver is version: {out!r}")
rc, out, err = ev("help char")
check(out.startswith("usage: characteristic"), f"help char is characteristic: {out!r}")
# Help paragraphs are filled to 80 columns (lists and examples stay as written).
for n in ("sweep", "characteristic", "equilibria", "limitcycle"):
    rc, out, err = ev("help " + n)
    para = [l for l in out.splitlines()[2:] if l and not l.startswith(" ")]
    check(para and all(len(l) <= 80 for l in para),
          f"help {n}: paragraph lines within 80 columns: {[l for l in para if len(l) > 80]}")
    check("Example:" in out.splitlines(), f"help {n}: 'Example:' on a line of its own")
done("test_help")
