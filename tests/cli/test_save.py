"""save writes the results journal's replay (src/cmd/cmd_journal.c): each result once, after
the results it was made from, with the parameters it ran with; a replay of the saved file in
a fresh process gives the same numbers and the same files.  The faults of the memo it
replaced are checked here: run 10; limitcycle; fatigue saved as three runs, an earlier
fatigue with options dropped, export not saved."""
import os
import re
import tempfile

from sslib import run, ev, eq, check, done


def saved_commands(path):
    """The commands of a saved script (no comments, no set lines)."""
    with open(path) as f:
        return [l for l in f.read().splitlines()
                if l and not l.startswith("#") and not l.startswith("set ") and l != "reset"]


def replay(src_dir, name, *extra, timeout=120):
    """Runs the saved script in a fresh directory (a fresh process); returns rc, out, err, dir."""
    d = tempfile.mkdtemp()
    with open(os.path.join(src_dir, name)) as f, open(os.path.join(d, name), "w") as g:
        g.write(f.read())
    rc, out, err = run("-q", name, *extra, cwd=d, timeout=timeout)
    return rc, out, err, d


def values(out, pattern):
    return re.findall(pattern, out, re.M)


def same_file(a, b):
    if not (os.path.exists(a) and os.path.exists(b)):
        return False
    with open(a, "rb") as f, open(b, "rb") as g:
        x, y = f.read(), g.read()
    return len(x) > 100 and x == y


# ---- a run and the commands on it are one run ------------------------------------------------
d = tempfile.mkdtemp()
for cmds, want in [("run 1", ["run 1"]),
                   ("run 1; limitcycle", ["run 1", "limitcycle"]),
                   ("run 1; limitcycle; fatigue", ["run 1", "limitcycle", "fatigue"])]:
    rc, out, err = ev(cmds + "; save s.ss", cwd=d)
    eq((rc, err), (0, ""), f"{cmds}: status")
    eq(saved_commands(os.path.join(d, "s.ss")), want, f"{cmds}: one run and the commands on it")

# ... and its replay gives the same cycle and damage
rc, out, err = ev("run 1; limitcycle; fatigue; save s.ss", cwd=d)
rc2, out2, err2, d2 = replay(d, "s.ss")
eq((rc2, err2), (0, ""), "replay of run, limitcycle, fatigue")
for pat in [r"period\s+(\S+) s", r"= (\S+) per second", r"cycles: (.*)$"]:
    a, b = values(out, pat), values(out2, pat)
    check(a and a == b, f"replay gives the same {pat}: {a} / {b}")
eq(out2.count("run 1 s:"), 0, "the replay is quiet (-q): no run summary")

# a later run does not make the cycle's run go: it is replayed before the cycle, once
rc, out, err = ev("run 1; limitcycle; fatigue; set M0 17000; run 0.5; save s.ss", cwd=d)
eq(saved_commands(os.path.join(d, "s.ss")), ["run 1", "limitcycle", "fatigue", "run 0.5"],
   "a later run after them")
# runs that nothing uses any more are not replayed
rc, out, err = ev("; ".join(f"run 0.0{i}" for i in range(1, 10)) + "; save s.ss", cwd=d)
eq(saved_commands(os.path.join(d, "s.ss")), ["run 0.09"], "only the last of nine runs")

# ---- an earlier fatigue with options is kept while its file is -----------------------------
d = tempfile.mkdtemp()
rc, out, err = ev("run 1; fatigue k 3 d 0.18 to f.json; fatigue bins 4; save s.ss", cwd=d)
eq((rc, err), (0, ""), "two fatigue counts: status")
eq(saved_commands(os.path.join(d, "s.ss")),
   ["run 1", "fatigue k 3 d 0.18 to f.json", "fatigue bins 4"], "both fatigue counts, in order")
rc2, out2, err2, d2 = replay(d, "s.ss")
eq((rc2, err2), (0, ""), "replay of the two counts")
check(same_file(os.path.join(d, "f.json"), os.path.join(d2, "f.json")),
      "the replay writes the same f.json")
a, b = values(out, r"= (\S+) per second"), values(out2, r"= (\S+) per second")
check(len(a) == 2 and a == b, f"the same damage rates: {a} / {b}")
# without a file, the later count replaces the earlier one
rc, out, err = ev("run 1; fatigue k 3 d 0.18; fatigue; save s.ss", cwd=d)
eq(saved_commands(os.path.join(d, "s.ss")), ["run 1", "fatigue"], "a replaced count goes")

# ---- export is saved, after the run it writes ----------------------------------------------
d = tempfile.mkdtemp()
rc, out, err = ev("set M0 16000; run 0.3; export a.csv w1 Mshaft; set M0 17000; run 0.2; "
                  "export b.csv; save s.ss", cwd=d)
eq((rc, err), (0, ""), "exports: status")
eq(saved_commands(os.path.join(d, "s.ss")),
   ["run 0.3", "export a.csv w1 Mshaft", "run 0.2", "export b.csv"], "both exports, each after its run")
with open(os.path.join(d, "s.ss")) as f:
    text = f.read()
at = [text.find(w) for w in ["set M0 16000", "run 0.3\n", "set M0 17000", "run 0.2\n"]]
check(-1 not in at and at == sorted(at), f"each run after its parameters:\n{text}")
rc2, out2, err2, d2 = replay(d, "s.ss")
eq((rc2, err2), (0, ""), "replay of the exports")
for n in ["a.csv", "b.csv"]:
    check(same_file(os.path.join(d, n), os.path.join(d2, n)), f"the replay writes the same {n}")
# a file written again by another command belongs to that one
rc, out, err = ev("run 0.2; export a.csv; plot friction to f.png; export f2.csv w1; "
                  "run 0.1; export a.csv w2; save s.ss", cwd=d)
eq(saved_commands(os.path.join(d, "s.ss")),
   ["run 0.2", "plot friction to f.png", "export f2.csv w1", "run 0.1", "export a.csv w2"],
   "the first a.csv is overwritten: not replayed")

# ---- figures: each after the results it draws ------------------------------------------------
d = tempfile.mkdtemp()
rc, out, err = ev("run 0.3; limitcycle; plot phase w1 twist to p.png; sweep M0 15000 15400 2 "
                  "transient 0.5 settle 0.2; plot sweep to s.png; run 0.2; save s.ss", cwd=d,
                  timeout=120)
eq((rc, err), (0, ""), "figures: status")
eq(saved_commands(os.path.join(d, "s.ss")),
   ["run 0.3", "limitcycle", "plot phase w1 twist to p.png",
    "sweep M0 15000 15400 2 transient 0.5 settle 0.2", "plot sweep to s.png", "run 0.2"],
   "the figures after their run, cycle and sweep")
rc2, out2, err2, d2 = replay(d, "s.ss")
eq((rc2, err2), (0, ""), "replay of the figures")
for n in ["p.png", "s.png"]:
    check(same_file(os.path.join(d, n), os.path.join(d2, n)), f"the replay draws the same {n}")

# a report is made from every result of the session: all its figures are replayed before it,
# also those beyond the latest six that are replayed for themselves
figs = [f"plot friction to f{i}.png" for i in range(9)]
rc, out, err = ev("run 0.2; " + "; ".join(figs) + "; save s.ss; report r; save t.ss", cwd=d,
                  timeout=120)
eq((rc, err), (0, ""), "report: status")
eq(saved_commands(os.path.join(d, "s.ss")), ["run 0.2"] + figs[3:], "the latest six figures")
eq(saved_commands(os.path.join(d, "t.ss")), ["run 0.2"] + figs + ["report r"],
   "every figure of the report before it")

# an example with two sweeps, each with its figures: the replay writes every file again
# (the memo replayed the figures of the first sweep before any sweep, and stopped there)
from sslib import SRC
d = tempfile.mkdtemp()
rc, out, err = run("-q", os.path.join(SRC, "share", "examples", "sweep_map.ss"), "-e", "save s.ss",
                   cwd=d, timeout=120)
eq((rc, err), (0, ""), "sweep_map.ss: status")
rc2, out2, err2, d2 = replay(d, "s.ss")
eq((rc2, err2), (0, ""), "sweep_map.ss: replay")
written = sorted(n for n in os.listdir(d) if n != "s.ss")
check(len(written) == 6 and all(same_file(os.path.join(d, n), os.path.join(d2, n)) for n in written),
      f"the replay writes the same {written}")

# ---- what cannot be replayed is commented out, with what depends on it -----------------------
d = tempfile.mkdtemp()
rc, out, err = ev("set chat_n 2 chat_window 1; run 1; plot time w1 to a.png; export a.csv; "
                  "save s.ss", "-k", cwd=d)
with open(os.path.join(d, "s.ss")) as f:
    text = f.read()
check("\n# run 1   (not replayed: it failed: chattering" in text, f"the failed run:\n{text}")
check("\n# plot time w1 to a.png   (not replayed: it uses the result of 'run 1', which is not "
      "replayed)\n" in text and "\n# export a.csv   (not replayed: it uses the result of 'run 1'"
      in text, f"and what was made from it:\n{text}")
rc2, out2, err2, d2 = replay(d, "s.ss")
eq((rc2, err2), (0, ""), "the script with a failed run replays")

done("test_save")
