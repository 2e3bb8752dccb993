"""save after Ctrl-C (issue 25, items 9 and 10): a saved script replays to what the session
computed, bit for bit, from any directory.  At the prompt (a pseudo-terminal, as a user
types), Ctrl-C stops a run, a basin, a branch onset; the session keeps the part computed,
and save writes it so that the replay in a fresh process and another directory computes the
same part: `run T stop T_REACHED`, `basin ... points LIST`, `sweep ... points LIST`,
`sweep ... follow ... first KUP,KDOWN`, `branch cycle ... points N`, `branch onset ... stop
R1,R2,...`, `branch onset ... curves stop C1,C2,R1,...`.  A friction table is saved by its absolute path with a hash of its points.  An
interrupted branch onset keeps what its rows computed (shown and written).

The run, basin, sweep, follow and branch cycle are stopped by the program's test hook
STICKSLIP_TEST_INTERRUPT_AFTER=[WHAT:]N (cmd_args.h: the SIGINT flag raised once the progress
line, or the one named WHAT, counts N), so that they are partial on any machine, however fast or
loaded; the onset once one of its two rows is done (the other stopped wherever it is), saved as
`branch onset ... stop R1,R2` (each row stopped where it stopped) and replayed to the same rows."""
import csv
import fcntl
import os
import pty
import re
import shutil
import struct
import termios
import tempfile
import time

from sslib import EXE, SRC, run, ev, eq, check, done, pty_read_until

ANSI = re.compile(rb"\x1b\[[0-9;?]*[A-Za-z]|\x1b[=>]|\r")


class Prompt:
    """stickslip at its prompt on a pseudo-terminal, in directory cwd."""

    def __init__(self, cwd, interrupt_after=None):
        # PAGER=cat: a long table (a branch of cycles) as it is, not in less
        env = dict(os.environ, XDG_STATE_HOME=tempfile.mkdtemp(), TERM="dumb",
                   INPUTRC="/dev/null", PAGER="cat")
        env.pop("STICKSLIP_TEST_INTERRUPT_AFTER", None)
        if interrupt_after is not None:  # the test hook: stopped once the progress counts N
            env["STICKSLIP_TEST_INTERRUPT_AFTER"] = str(interrupt_after)
        self.pid, self.fd = pty.fork()
        if self.pid == 0:
            os.chdir(cwd)
            fcntl.ioctl(0, termios.TIOCSWINSZ, struct.pack("HHHH", 50, 200, 0, 0))
            os.execve(EXE, [EXE], env)
        self.buf = b""
        self.wait_for("stickslip> ")

    def text(self):
        return ANSI.sub(b"", self.buf).decode("utf-8", "replace")

    def wait_for(self, pattern, timeout=120.0):
        self.buf, ok = pty_read_until(
            self.fd, self.buf,
            lambda b: pattern in ANSI.sub(b"", b).decode("utf-8", "replace"), timeout)
        return ok

    def do(self, line, timeout=120.0):
        """Sends a line, waits for the next prompt, returns what it printed."""
        self.buf = b""
        os.write(self.fd, line.encode() + b"\r")
        self.wait_for("stickslip> ", timeout)
        return self.text()

    def interrupt(self, line, after, timeout=120.0, until=None):
        """Sends a line, then Ctrl-C `after` seconds later (or as soon as the output
        matches the regular expression `until`); returns the output."""
        self.buf = b""
        os.write(self.fd, line.encode() + b"\r")
        end = time.time() + after
        while time.time() < end and not (until and re.search(until, self.text())):
            self.wait_for("\x00", 0.05)  # reads for a moment
        os.write(self.fd, b"\x03")
        self.wait_for("stickslip> ", timeout)
        return self.text()

    def quit(self):
        os.write(self.fd, b"quit\r")
        try:
            os.waitpid(self.pid, 0)
        except ChildProcessError:
            pass


def replay(src_dir, name, *files):
    """Copies the saved script (only it) to a fresh directory and runs it there."""
    d = tempfile.mkdtemp()
    shutil.copy(os.path.join(src_dir, name), d)
    rc, out, err = run("-q", name, cwd=d, timeout=300)
    return rc, out, err, d


def same_bytes(a, b):
    if not (os.path.exists(a) and os.path.exists(b)):
        return False
    with open(a, "rb") as f, open(b, "rb") as g:
        return f.read() == g.read()


def commands(path):
    with open(path) as f:
        return [l for l in f.read().splitlines() if l and not l.startswith("set ")
                and not l.startswith("# ") and l != "reset" and not l.startswith("# stickslip")]


# ---- an interrupted run: saved as the run computed, replayed bit for bit ------------------
for method in ["radau", "bdf"]:
    d = tempfile.mkdtemp()
    p = Prompt(d, interrupt_after=1000)  # a thousandth of the span: at t = 1 s
    p.do(f"set method {method}")
    out = p.do("run 1000", timeout=300)
    check("PARTIAL, stopped at t = 1.0" in out, f"{method}: run 1000 was interrupted at 1 s: {out!r}")
    p.do("export r.csv t w1 w2 Mshaft mode1 mode2")
    p.do("save s.ss")
    p.quit()
    cmds = commands(os.path.join(d, "s.ss"))
    m = re.match(r"run 1000 stop (\S+)$", cmds[0]) if cmds else None
    check(m is not None, f"{method}: the interrupted run is saved as run 1000 stop T: {cmds}")
    with open(os.path.join(d, "r.csv")) as f:
        last_t = f.read().splitlines()[-1].split(",")[0]
    check(m and 0 < float(m.group(1)) - float(last_t) < 0.001,
          f"{method}: stop {m and m.group(1)} is where the run stopped (last point {last_t})")
    rc, out, err, d2 = replay(d, "s.ss")
    eq((rc, err), (0, ""), f"{method}: replay of the interrupted run")
    check(same_bytes(os.path.join(d, "r.csv"), os.path.join(d2, "r.csv")),
          f"{method}: the replay's run is the interrupted one, every number the same")

# run T stop T1 itself: checked like any argument
for cmd, want in [("run 1 stop 2", "run: stop T1 = 2 s: expected a time after 0 and before T = 1 s"),
                  ("run 1 stop", "run: stop needs a time T1 (s); usage: run T [stop T1] [as NAME]"),
                  ("run 1 halt 0.5", "run: unexpected 'halt': accepted stop, as; usage: run T [stop T1] [as NAME]")]:
    rc, out, err = ev(cmd)
    eq((rc, err.splitlines()[0]), (1, "-e:1: " + want), cmd)
rc, out, err = ev("run 0.5 stop 0.2; show run")
check(rc == 0 and "PARTIAL" in out, f"run 0.5 stop 0.2 is a partial run: {out!r}")

# ---- an interrupted basin and its figure ------------------------------------------------------
d = tempfile.mkdtemp()
p = Prompt(d, interrupt_after=5)  # stopped once 5 of the 100 points are done
out = p.do("basin w1 3 4 10 w2 3 4 10 transient 0.2 to b.csv", timeout=300)
check("basin stopped:" in out, f"the basin was interrupted: {out!r}")
out = p.do("plot basin to p.png")
check("wrote p.png" in out, f"plot basin of the partial basin: {out!r}")
p.do("save s.ss")
p.quit()
cmds = commands(os.path.join(d, "s.ss"))
check(len(cmds) == 2 and re.match(r"basin w1 3 4 10 w2 3 4 10 transient 0.2 to b.csv points [0-9,-]+$",
                                  cmds[0]) and cmds[1] == "plot basin to p.png",
      f"the basin saved with the points it computed, then its figure: {cmds}")
rc, out, err, d2 = replay(d, "s.ss")
eq((rc, err), (0, ""), "replay of the interrupted basin and its figure")
check(same_bytes(os.path.join(d, "b.csv"), os.path.join(d2, "b.csv")),
      "the replay computes the same points of the basin, every number the same")
check(same_bytes(os.path.join(d, "p.png"), os.path.join(d2, "p.png")),
      "and draws the same figure")
with open(os.path.join(d, "b.csv")) as f:
    rows = len(f.read().splitlines()) - 1
check(0 < rows < 100, f"the basin was partial: {rows} of 100 points")
# points LIST checked like any argument
rc, out, err = ev("basin w1 3 4 2 w2 3 4 2 points 0-9")
eq((rc, err.splitlines()[0]), (1, "-e:1: basin: points 0-9: outside the grid (grid indices 0 .. 3)"),
   "points outside the grid")
rc, out, err = ev("basin w1 3 4 2 w2 3 4 2 points 1,x")
check(rc == 1 and "points '1,x': expected grid indices and ranges" in err, f"bad points: {err!r}")

# ---- an interrupted sweep, sweep follow and branch cycle: saved as what they computed -------
def interrupted_replays(setup, line, after, files, saved_re, what):
    """Runs setup, then line stopped by the test hook once its progress counts `after`,
    saves; the saved script (its command matching saved_re) replays in another directory to
    the same files, byte for byte."""
    d = tempfile.mkdtemp()
    p = Prompt(d, interrupt_after=after)
    for l in setup:
        p.do(l, timeout=300)
    out = p.do(line, timeout=300)
    check("interrupted" in out or "stopped" in out, f"{what} was interrupted: {out[-600:]!r}")
    p.do("save s.ss")
    p.quit()
    cmds = commands(os.path.join(d, "s.ss"))
    check(any(re.match(saved_re, c) for c in cmds), f"{what}: saved as {saved_re}: {cmds}")
    rc, out, err, d2 = replay(d, "s.ss")
    eq((rc, err), (0, ""), f"{what}: the replay runs")
    for f in files:
        check(same_bytes(os.path.join(d, f), os.path.join(d2, f)),
              f"{what}: the replay writes the same {f}, every number the same")
    return d


d = interrupted_replays([], "sweep M0 14000 17000 24 transient 1 to sw.csv", 3, ["sw.csv"],
                        r"sweep M0 14000 17000 24 transient 1 to sw.csv points [0-9,-]+$",
                        "the sweep")
with open(os.path.join(d, "sw.csv")) as f:
    rows = [l.split(",") for l in f.read().splitlines()[1:]]
done_rows = sum(1 for r in rows if r[2] == "1")
check(3 <= done_rows < 24, f"the sweep was partial: {done_rows} of 24 points")
rc, out, err = ev("sweep M0 1 2 3 points 5")
eq((rc, err.splitlines()[0] if err else ""),
   (1, "-e:1: sweep: points 5-5: outside the grid (grid indices 0 .. 2)"), "sweep points outside")

# 20 of 32: both directions (on two threads) have begun, whichever ran ahead
d = interrupted_replays([], "sweep M0 14800 15400 16 follow both transient 1 to fo.csv", 20,
                        ["fo.csv"],
                        r"sweep M0 14800 15400 16 follow both transient 1 to fo.csv first \d+,\d+$",
                        "the follow")
rc, out, err = ev("sweep M0 1 2 3 follow up first 4")
check(rc == 1 and "first '4': expected K with 1 <= K <= N = 3" in err, f"follow first K: {err!r}")
rc, out, err = ev("sweep M0 15000 15100 3 follow both transient 0.2 first 1,1")
rows = [l for l in out.splitlines() if re.match(r"  (up|down) ", l)]
check(rc == 0 and err == "" and [r.split()[:2] for r in rows] == [["up", "15000"], ["down", "15100"]],
      f"follow first 1,1 computes the first point of each direction: {rows} {err!r}")

d = interrupted_replays(["run 3", "limitcycle"], "branch cycle M0 14500 to bc.csv",
                        "branch cycle:20000",
                        ["bc.csv"], r"branch cycle M0 14500 to bc.csv nonsmooth off points \d+$",
                        "the branch cycle")  # 2% of its way to 14500 (it turns at 15245)

# a curve of cycles' bifurcations (branch lpc|ns|pd) stopped after 6 of its points: saved as
# the points each of its two walks had (stop F,B), replayed to the same curve
d = interrupted_replays(["set M0 15100", "branch cycle M0 16000 from hopf nonsmooth off"],
                        "branch ns M0 Km -14000 -4000 to ns.csv", "branch ns:6", ["ns.csv"],
                        r"branch ns M0 Km -14000 -4000 to ns.csv stop \d+,\d+$", "the ns curve")
with open(os.path.join(d, "ns.csv")) as f:
    n_ns = len(f.read().splitlines()) - 1
check(6 <= n_ns < 20, f"the ns curve was partial: {n_ns} points")
rc, out, err = ev("branch ns M0 Km -14000 -4000 stop 3")
check(rc == 1 and "stop '3': expected F,B" in err, f"stop without B: {err!r}")

# ---- a friction table replayed from another directory -----------------------------------------
d = tempfile.mkdtemp()
shutil.copy(os.path.join(SRC, "share", "examples", "adhesion_wet.csv"), os.path.join(d, "w.csv"))
rc, out, err = ev("set friction table w.csv; run 0.5; export r.csv t w1 Mshaft; save s.ss", cwd=d)
eq((rc, err), (0, ""), "a run with a table law, saved")
with open(os.path.join(d, "s.ss")) as f:
    saved = f.read()
check(f"set friction table {os.path.realpath(d)}/w.csv hash " in saved,
      f"the table saved by its absolute path and a hash: {saved!r}")
rc, out, err, d2 = replay(d, "s.ss")
eq((rc, err), (0, ""), "the table's session replayed from another directory")
check(same_bytes(os.path.join(d, "r.csv"), os.path.join(d2, "r.csv")),
      "the replay with the table gives the same run, every number the same")
# a table file that no longer holds the curve is refused, by name
with open(os.path.join(d, "w.csv")) as f:
    text = f.read()
with open(os.path.join(d, "w.csv"), "w") as f:
    f.write(text.replace("0.002, 0.0286601", "0.002, 0.0286602"))
rc, out, err, d2 = replay(d, "s.ss")
check(rc == 1 and "holds another curve than the session was saved with" in err,
      f"a changed table is refused: {err!r}")

# ---- an interrupted branch onset: the rows done kept, and replayed as they were ----------------
# the two rows run side by side; the test hook stops the onset once one row is done, so that
# the other is stopped partway (wherever it is: in its Hopf search, its branch of cycles, the
# branch followed on or the probes above it)
d = tempfile.mkdtemp()
p = Prompt(d, interrupt_after="branch onset:1")
out = p.do("branch onset M0 Km -14000 -12000 2 to part.csv", timeout=300)
check("onset: stopped; the rows done are kept" in out, f"the onset was interrupted: {out!r}")
m = re.search(r"\(\S+ s; (\d+) integrator steps\)", out)
check(m and int(m.group(1)) > 0, f"the steps of the rows computed are counted: {m and m.group(0)}")
p.do("plot onset to o.png")
p.do("save s.ss")
p.quit()
with open(os.path.join(d, "part.csv")) as f:
    rows = list(csv.reader(f))[1:]
status = [r[13] for r in rows]
check(status.count("ok") == 1 and len(rows) == 2,
      f"one row done, the other stopped: {status}")
done_row = rows[status.index("ok")]
check(done_row[1] != "NaN" and int(done_row[11]) > 0 and re.match(r"1\d{4}\.", done_row[1]),
      f"the row done has its Hopf point and its cycles: {done_row[:14]}")
table = [l for l in out.splitlines() if re.match(r"\s+-1[34]000\s", l)]
check(any(re.match(r"\s+-1[34]000\s+1\d{4}\.\d\d\s", l) for l in table),
      f"the table shows the row done: {table}")
cmds = commands(os.path.join(d, "s.ss"))
m = [re.match(r"branch onset M0 Km -14000 -12000 2 to part.csv stop (\S+)$", c) for c in cmds]
m = [x for x in m if x]
check(len(m) == 1 and "plot onset to o.png" in cmds,
      f"the onset saved with where each row stopped, then its figure: {cmds}")
halts = m[0].group(1).split(",") if m else []
check(len(halts) == 2 and halts[status.index("ok")] == "all" and
      re.match(r"^(none|\d+(\+\d+)?(p\d+)?)$", halts[1 - status.index("ok")]),
      f"the row done replays in full, the other as far as it came: {halts}")
print(f"  (the onset was saved as stop {','.join(halts)})")
rc, out, err, d2 = replay(d, "s.ss")
eq((rc, err), (0, ""), "replay of the interrupted onset and its figure")
check(same_bytes(os.path.join(d, "part.csv"), os.path.join(d2, "part.csv")),
      "the replay computes the same rows, as far as each came, every number the same")
check(same_bytes(os.path.join(d, "o.png"), os.path.join(d2, "o.png")), "and draws the same figure")
check("as far as the interrupted onset computed it" in out, f"the replay says so: {out[-400:]!r}")
# stop R1,R2 given directly: a row stopped after its Hopf point, the other after 3 cycles
rc, out, err = ev("branch onset M0 Km -14000 -12000 2 stop 0,3 to x.csv; save -", cwd=d)
eq((rc, err), (0, ""), "branch onset ... stop 0,3")
with open(os.path.join(d, "x.csv")) as f:
    rows = list(csv.reader(f))[1:]
check(rows[0][1] != "NaN" and rows[0][11] == "0" and "before the first cycle" in rows[0][13] and
      rows[1][11] == "3" and "interrupted at M0 = " in rows[1][13],
      f"stop 0,3: the Hopf point alone, and 3 cycles: {[r[:14] for r in rows]}")
check("branch onset M0 Km -14000 -12000 2 to x.csv stop 0,3\n" in out,
      f"and save writes it as it was given: {out[-300:]!r}")
for arg, what in [("stop 1", "expected 2 words, one a row"), ("stop 1,x", "expected 2 words"),
                  ("stop 1,2,3", "expected 2 words"), ("stop", "missing R1,R2,... after 'stop'")]:
    rc, out, err = ev(f"branch onset M0 Km -14000 -12000 2 {arg}")
    check(rc == 1 and what in err, f"{arg}: {err!r}")

# ---- an interrupted onset chart (branch onset ... curves): saved as where each curve and row
# stopped (stop C1,C2,R1,...: the fold and Neimark-Sacker curves' walks F/B, "-" for a walk that
# ran to its end, then the rows), replayed to the same curves and rows.  The test hook stops it
# once the fold curve's walk has 2 points; the Neimark-Sacker curve beside it (on the other
# thread) stops wherever it is, and the rows are not computed.
d = tempfile.mkdtemp()
p = Prompt(d, interrupt_after="onset curves:2")
out = p.do("branch onset M0 Km -10400 -10000 2 curves to ch.csv", timeout=300)
check("onset: stopped" in out, f"the chart was interrupted: {out[-600:]!r}")
p.do("plot onset to oc.png")
p.do("save s.ss")
p.quit()


def chart_lines(text):
    return [l for l in text.splitlines() if re.match(r"\s+-10[04]00\s", l) or " curve: " in l]


shown = chart_lines(out)
check(len(shown) == 4 and any(re.match(r"  fold curve: \d+ points, .*stopped", l) for l in shown),
      f"the rows and the stopped curves shown: {shown}")
cmds = commands(os.path.join(d, "s.ss"))
m = [re.match(r"branch onset M0 Km -10400 -10000 2 curves to ch.csv stop (\S+)$", c) for c in cmds]
m = [x for x in m if x]
words = m[0].group(1).split(",") if m else []
check(len(m) == 1 and len(words) == 4 and all(re.match(r"^(\d+|-)/(\d+|-)$", w) for w in words[:2])
      and "2" in words[0].split("/") and words[2:] == ["none", "none"],
      f"the chart saved with where its curves stopped (the fold curve's walk at 2) and its rows: {cmds}")
rc, out, err, d2 = replay(d, "s.ss")
eq((rc, err), (0, ""), "replay of the interrupted chart")
eq(chart_lines(out), shown, "the replay prints the same rows and curves")
check(same_bytes(os.path.join(d, "ch.csv"), os.path.join(d2, "ch.csv")), "the same CSV")
check(same_bytes(os.path.join(d, "oc.png"), os.path.join(d2, "oc.png")), "the same chart figure")
for arg, what in [("stop all,all,all", "expected 4 words, the fold curve's and the Neimark-Sacker"),
                  ("stop none,all,none,none", "expected 4 words"),
                  ("stop all,3/x,none,none", "expected 4 words"),
                  ("stop all,all,3,none", "expected 4 words")]:  # a chart's row has no branch
    rc, out, err = ev(f"branch onset M0 Km -10400 -10000 2 curves {arg}")
    check(rc == 1 and what in err, f"curves {arg}: {err!r}")

# ---- an interrupted branch hopf or branch steady keeps nothing, and save replays nothing of it ----
# (each takes well under a second at its usual sizes; 3000 rows of hopf take long enough to stop)
d = tempfile.mkdtemp()
p = Prompt(d)
p.do("branch steady M0 10000 20000")
out = p.interrupt("branch hopf M0 Km -20000 -5000 3000", 0.7, timeout=300)
check("stopped: nothing printed" in out, f"branch hopf was interrupted: {out[-300:]!r}")
out = p.do("plot map to m.png")
check("wrote m.png" not in out, f"no map after the interrupted branch hopf: {out[-300:]!r}")
p.do("plot branch to b.png")
p.do("save s.ss")
p.quit()
cmds = commands(os.path.join(d, "s.ss"))
eq(cmds, ["branch steady M0 10000 20000", "plot branch to b.png"],
   "save: the branch steady before it and its figure, nothing of the interrupted branch hopf")
rc, out, err, d2 = replay(d, "s.ss")
eq((rc, err), (0, ""), "the replay")
check(same_bytes(os.path.join(d, "b.png"), os.path.join(d2, "b.png")), "the same figure")
done("test_save_partial")
