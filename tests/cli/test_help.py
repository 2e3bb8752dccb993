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


def helps(topics):
    """help TOPIC for each topic, all in one process (a process each cost 0.03 s, 0.3 s under
    ASAN, three times over the commands); {topic: (status, text)}.  Where the batch fails, each
    topic is asked alone, so that the failing one is named."""
    marks = "; ".join(f"echo @@@@ {i}; help {t}" for i, t in enumerate(topics))
    rc, out, err = ev(marks)
    if rc == 0 and err == "":
        parts = out.split("@@@@ ")[1:]
        if len(parts) == len(topics):
            return {t: (0, parts[i].split("\n", 1)[1]) for i, t in enumerate(topics)}
    return {t: ev("help " + t)[:2] for t in topics}


texts = helps(names)
examples = {}
for n in names:
    rc, text = texts[n]
    eq(rc, 0, f"help {n}: status")
    lines = text.splitlines()
    check(len(lines) >= 4, f"help {n}: at least usage, summary, text and example")
    check(lines and lines[0].startswith("usage: " + n), f"help {n}: starts with its usage: {lines[:1]}")
    check("Example:" in text, f"help {n}: has an example")
    # The example is a valid command line (its first word is a command).
    ex = text.split("Example:\n", 1)[-1].splitlines()[0].strip().split("#")[0]
    examples[n] = ex
firsts = helps(sorted({ex.split()[0] for ex in examples.values() if ex.split()}))
for n, ex in examples.items():
    check(ex.split() and firsts[ex.split()[0]][0] == 0, f"help {n}: example {ex!r} names a command")
# Every example in the help texts runs without an error (after a short run,
# in a scratch directory where share/ points at the examples).
import os, tempfile
from sslib import run, SRC
scratch = tempfile.mkdtemp()
os.symlink(os.path.join(os.path.abspath(SRC), "share"), os.path.join(scratch, "share"))
# A few examples take seconds (10 s under ASAN): CI time is short.  Each of them runs
# here as the same command line on a cheaper case (the same words, fewer points or a
# shorter range), which checks that it parses and runs; each key is the example's exact
# text, so an example that is changed runs as written.  What the full ones compute is
# asserted elsewhere, as the comment says.
CHEAPER = {
    # the branch from the Hopf point and its NS curve to R1: test_save_partial.py (the same
    # lines, the curve interrupted), test_onset.py (the branch from hopf), tests/analysis
    "set M0 15100; branch cycle M0 16000 from hopf; branch ns M0 Km -14000 -4000":
        "set M0 15100; branch cycle M0 16000 from hopf nonsmooth off; "
        "branch ns M0 Km -14000 -4000 points 6",
    # the onset rows at Km -10000 and -9500: test_onset.py; here a second row without a
    # Hopf point (Km 0), which costs nothing
    "branch onset M0 Km -10000 -9500 2 to onset.csv": "branch onset M0 Km -10000 0 2 to onset.csv",
    # a 5 by 3 grid around the cycle: 2 by 2
    "limitcycle; basin twist -3e-3 5e-3 5 w1 2.6 3.8 3 around cycle to basin.csv":
        "limitcycle; basin twist -3e-3 5e-3 2 w1 2.6 3.8 2 around cycle to basin.csv",
}
# report NAME, the same words, is run by test_report_browser.py (report r, in both builds)
# and by the paper suite (tests/paper/): its three 10 s transients are not run again here.
ELSEWHERE = {"report paper"}
for n in names:
    text = texts[n][1]
    for ex in text.split("Example:\n", 1)[-1].splitlines():
        ex = ex.strip()
        if not ex or ex in ELSEWHERE:
            continue
        ex = CHEAPER.get(ex, ex.replace("run 10", "run 0.1"))  # keep the suite fast
        rc, o, e = run("-q", "-e", "run 0.05", "-e", ex, cwd=scratch)
        eq((rc, e), (0, ""), f"help {n}: the example {ex!r} runs")
used = {ex.strip() for n in names for ex in texts[n][1].split("Example:\n", 1)[-1].splitlines()}
for ex in list(CHEAPER) + list(ELSEWHERE):
    check(ex in used, f"the example {ex!r} that is run cheaper or elsewhere is still in a help text")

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
