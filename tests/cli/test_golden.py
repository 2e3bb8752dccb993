"""Replay: the example scripts of share/examples run, and their output is
compared with tests/cli/golden/NAME.out token by token, numbers to a relative
tolerance of RTOL ('*' in a golden file matches anything: wall times and
integrator counters, which change when the solver is tuned).  Then `save`
followed by a replay must give the same numbers bit for bit.

  python3 test_golden.py [EXE] [--update]   rewrites the golden files."""
import glob
import os
import re
import shutil
import sys
import tempfile

from sslib import run, eq, check, compare_tokens, done, SRC

RTOL = 1e-5  # event times and state values: a few digits above rtol = 1e-8
UPDATE = "--update" in sys.argv

EX = os.path.join(SRC, "share", "examples")
GOLD = os.path.join(SRC, "tests", "cli", "golden")


def wildcard(text):
    """Golden text with the machine-dependent tokens replaced by '*'."""
    out = []
    for line in text.splitlines():
        line = re.sub(r"in \S+ s wall", "in * s wall", line)
        if line.lstrip().startswith("integrator:"):
            line = re.sub(r"\d+", "*", line)
        out.append(line)
    return "\n".join(out) + "\n"


# The examples owned by the cli tests; others' examples (paper.ss) have
# their own checks.
OWN = ["quickstart", "regularised"]
examples = [os.path.join(EX, n + ".ss") for n in OWN]
check(all(os.path.exists(e) for e in examples), f"example scripts in {EX}: {examples}")
for ex in examples:
    name = os.path.splitext(os.path.basename(ex))[0]
    d = tempfile.mkdtemp()
    rc, out, err = run(ex, cwd=d)
    eq(rc, 0, f"{name}: exit status (stderr {err!r})")
    eq(err, "", f"{name}: nothing on stderr")
    gold = os.path.join(GOLD, name + ".out")
    if UPDATE:
        with open(gold, "w") as f:
            f.write(wildcard(out))
        print("wrote", gold)
        continue
    check(os.path.exists(gold), f"{name}: golden file {gold}")
    if not os.path.exists(gold):
        continue
    with open(gold) as f:
        want = f.read()
    diff = compare_tokens(out, want, RTOL)
    check(diff is None, f"{name}: output differs from {gold}: {diff}")

    # save, then replay the saved script: the CSV must be identical.
    csvs = sorted(glob.glob(os.path.join(d, "*.csv")))
    check(len(csvs) == 1, f"{name}: one CSV written ({csvs})")
    if len(csvs) != 1:
        continue
    with open(csvs[0]) as f:
        header = f.readline().strip().split(",")
    rc, out, err = run("-q", ex, "-e", "save saved.ss; show params", cwd=d)
    eq(rc, 0, f"{name}: save ({err})")
    r2 = tempfile.mkdtemp()
    shutil.copy(os.path.join(d, "saved.ss"), r2)
    series = [h.split(" [")[0] for h in header if not h.startswith("t ")]
    rc, out2, err = run("-q", "saved.ss", "-e",
                        "export replay.csv " + " ".join(series) + "; show params", cwd=r2)
    eq(rc, 0, f"{name}: replay of the saved script ({err})")
    with open(csvs[0], "rb") as a, open(os.path.join(r2, "replay.csv"), "rb") as b:
        ca, cb = a.read(), b.read()
    check(len(ca) > 1000 and ca == cb, f"{name}: replayed CSV identical bit for bit")
    # The parameter table after the replay is the same as in the session.
    tail = lambda t: t[t.rfind("     name"):] if "     name" in t else t
    eq(tail(out2), tail(out), f"{name}: parameters after the replay")

# A session that changes parameters after its run: save must replay the run
# with the parameters it used, then restore the later ones.
d = tempfile.mkdtemp()
rc, out, err = run("-q", "-e", "set M0 16000 w1_0 3.3 rtol 1e-9; run 0.2; "
                   "set M0 18000 friction regularised; export a.csv; save s.ss; show params", cwd=d)
eq(rc, 0, f"mixed session ({err})")
with open(os.path.join(d, "s.ss")) as f:
    saved = f.read()
check("run 0.2\n" in saved and "set M0 16000" in saved and "set M0 18000" in saved,
      f"saved script holds both parameter sets and the run:\n{saved}")
check(saved.index("set M0 16000") < saved.index("run 0.2") < saved.index("set M0 18000"),
      "the run is replayed between its parameters and the later ones")
rc, out2, err = run("-q", "s.ss", "-e", "export b.csv; show params", cwd=d)
eq(rc, 0, f"replay ({err})")
with open(os.path.join(d, "a.csv"), "rb") as a, open(os.path.join(d, "b.csv"), "rb") as b:
    check(a.read() == b.read(), "mixed session: CSV identical after replay")
eq(out2, out, "mixed session: the same parameters after replay")

done("test_golden")
