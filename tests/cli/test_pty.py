"""The real prompt through a pseudo-terminal: completion, history (also across
sessions), Ctrl-C at the prompt and during a run, Ctrl-D."""
import fcntl
import os
import pty
import struct
import termios
import re
import select
import signal
import sys
import tempfile
import time

from sslib import EXE, eq, check, done, pty_read_until

STATE = tempfile.mkdtemp()
ANSI = re.compile(rb"\x1b\[[0-9;?]*[A-Za-z]|\x1b[=>]|\r")


class Repl:
    def __init__(self, cols=200, env_extra=None):
        # PAGER=cat: long output (help) as it is, not in less (the pager has
        # its own test, tests/cli/test_termimg.py)
        env = dict(os.environ, XDG_STATE_HOME=STATE, TERM="xterm", INPUTRC="/dev/null",
                   COLUMNS=str(cols), LINES="50", PAGER="cat")
        env.update(env_extra or {})
        self.pid, self.fd = pty.fork()
        if self.pid == 0:
            # the terminal's size, as a terminal emulator sets it
            fcntl.ioctl(0, termios.TIOCSWINSZ, struct.pack("HHHH", 50, cols, 0, 0))
            os.execve(EXE, [EXE], env)
        self.buf = b""

    def read_until(self, pattern, timeout=10.0):
        """Reads until the cleaned output (since the last mark) contains pattern."""
        self.buf, ok = pty_read_until(self.fd, self.buf,
                                      lambda b: pattern.encode() in ANSI.sub(b"", b), timeout)
        return ok

    def text(self):
        return ANSI.sub(b"", self.buf).decode("utf-8", "replace")

    def mark(self):
        self.buf = b""

    def do(self, line, timeout=10.0):
        """Sends a command and waits for the next prompt; returns the output."""
        self.mark()
        self.send(line + "\r")
        end = time.time() + timeout
        while time.time() < end:
            t = self.text()
            if "\n" in t and t.endswith("stickslip> "):
                return t
            self.read_until("\x00", timeout=0.05)
        return self.text()

    def send(self, s):
        os.write(self.fd, s.encode() if isinstance(s, str) else s)

    def wait(self):
        _, status = os.waitpid(self.pid, 0)
        return os.waitstatus_to_exitcode(status)


r = Repl()
check(r.read_until("stickslip> "), "the prompt appears")
# Completion: `set M` + Tab gives M0.
r.mark()
r.send("set M\t")
check(r.read_until("set M0 "), f"set M<Tab> completes to M0: {r.text()!r}")
t = r.do("17000")
t = r.do("show M0")
check("M0 = 17000 Nm" in t, f"show M0 after completion: {t!r}")
# Choice values: `set friction <Tab><Tab>` lists exact and regularised.
r.mark()
r.send("set friction \t\t")
check(r.read_until("regularised"), f"choices listed: {r.text()!r}")
check("exact" in r.text(), "exact listed")
r.send("\x15")  # Ctrl-U clears the line
# Sub-commands of show, and file names after load.
r.mark()
r.send("show ser\t")
check(r.read_until("show series "), f"show ser<Tab>: {r.text()!r}")
r.send("\x15")
# Every position completes from the command's own table.
for line, want in [("sweep M0 1 2 3 ", ["transient", "threads", "boundary", "track", "shard"]),
                   ("sweep M0 1 2 3 track ", ["largest", "least", "most"]),
                   ("plot time w1 to x.png ", ["size", "dpi", "title", "from", "until"]),
                   ("fatigue ", ["Mshaft", "cycle", "Sref"])]:
    r.mark()
    r.send(line + "\t\t")
    ok = all(r.read_until(w, timeout=3) for w in want)
    check(ok, f"{line!r}<Tab><Tab> lists {want}: {r.text()!r}")
    if line == "fatigue ":
        listing = r.text().split("\n", 1)[-1]
        check(" w1 " not in listing and "Mshaft" in listing,
              f"fatigue does not offer rates it rejects: {r.text()!r}")
    r.send("\x15")
r.mark()
r.send("equilibria \t")
check(r.read_until("equilibria to "), f"equilibria <Tab> completes to `to`: {r.text()!r}")
r.send("\x15")
# On a loaded description its own parameters and series complete, the
# paper's table's do not; back on the paper's drive the table's again.
t = r.do("drive load quill")
r.mark()
r.send("set coupling.\t\t")
check(r.read_until("coupling.k", timeout=3) and "coupling.c" in r.text(),
      f"set coupling.<Tab><Tab> lists coupling.c coupling.k: {r.text()!r}")
r.send("\x15")
r.mark()
r.send("export x.csv w.wheel\t\t")
check(r.read_until("w.wheel2", timeout=3) and "w.wheel1" in r.text(),
      f"export x.csv w.wheel<Tab><Tab> lists the wheels' rates: {r.text()!r}")
r.send("\x15")
r.mark()
r.send("basin w.wheel1 0 1 2 \t\t")
check(r.read_until("w.wheel2", timeout=3) and all(w in r.text() for w in (
      "axle.twist", "coupling.twist", "mesh.twist", "quill.twist", "w.rotor", "w.hollow")), f"basin's second coordinate offers quill's rates "
      f"and twists: {r.text()!r}")
r.send("\x15")
r.mark()
r.send("set k\t\t")
r.read_until("\x00", timeout=1)
check("k1" not in r.text(), f"set k<Tab> offers no k1 on quill: {r.text()!r}")
r.send("\x15")
t = r.do("drive load paper")
r.mark()
r.send("set k1\t")
check(r.read_until("set k1 "), f"set k1<Tab> on the paper's drive again: {r.text()!r}")
r.send("\x15")
# The names of results after `of` (plot, export), and for drop and compare
t = r.do("run 0.05 as alpha; run 0.05 as alps")
for line in ["plot time w1 of alp", "plot phase w1 twist of alpha alp", "drop alp", "compare alp"]:
    r.mark()
    r.send(line + "\t\t")
    check(r.read_until("alps", timeout=3) and "alpha" in r.text().split(line, 1)[-1],
          f"{line!r}<Tab><Tab> lists the named results alpha alps: {r.text()!r}")
    r.send("\x15")
os.makedirs(os.path.join(STATE, "dir with space"), exist_ok=True)
open(os.path.join(STATE, "dir with space", "script1.ss"), "w").write("echo loaded\n")
r.mark()
r.send(f"load {STATE}/dir\t")
check(r.read_until("dir with space/"), f"file names complete, quoted: {r.text()!r}")
r.send("scr\t")
check(r.read_until("script1.ss"), f"inside the directory: {r.text()!r}")
r.mark()
t = r.do("")
check("loaded" in t, f"the completed file name loads: {t!r}")
# Ctrl-C at the prompt clears the line; nothing runs.
r.mark()
r.send("set Km 5")
r.read_until("set Km 5")
r.send("\x03")
check(r.read_until("^C"), "^C shown")
check(r.read_until("stickslip> "), "a fresh prompt after Ctrl-C")
t = r.do("show Km")
check("Km = -10000 Nms/rad" in t, f"the abandoned line did not run: {t!r}")
# History: Up recalls the last line, Up Up the one before.
r.mark()
r.send("\x1b[A")
check(r.read_until("show Km"), "Up recalls show Km")
r.send("\x1b[A")
t = r.do("")
check("loaded" in t, f"Up Up recalls the load line: {t!r}")
# An error keeps the session.
t = r.do("set M0 15,3")
check("error: set: M0: '15,3' is not a number" in t, f"error at the prompt: {t!r}")
t = r.do("show M0")
check("M0 = 17000 Nm" in t, f"M0 unchanged after the error: {t!r}")
# Ctrl-C during a long run: the prompt comes back, the run is partial.
r.do("set dt 1e-4 maxpoints 1e7")
r.mark()
r.send("run 500\r")
time.sleep(0.8)
r.send("\x03")
check(r.read_until("PARTIAL, stopped at t = ", timeout=20), f"the run stops: {r.text()!r}")
check(r.read_until("stickslip> ", timeout=20), "the prompt comes back")
check("interrupted at t = " in r.text(), f"the interruption is reported: {r.text()!r}")
t = r.do("show M0")
check("M0 = 17000 Nm" in t, "show M0 still works")
t = r.do("stats")
check(re.search(r"\npartial +yes\n", t), f"the run is marked partial: {t!r}")
# Ctrl-C during a long render: the figure is not written, the prompt returns.
r.do("set dt 1e-3 maxpoints 1e6")
r.do("run 10", timeout=60)
big = os.path.join(STATE, "big.png")
# four panels of 10 s at dt = 1e-3, 40 million pixels: about 0.7 s of drawing
# and encoding on a quiet machine with the plain build, so Ctrl-C comes while
# it draws (the encoding also honours it).  The whole render is timed first
# on this machine and build (a sanitizer build or a loaded machine is several
# times slower): Ctrl-C must cut it short, not merely come before its end.
fig = "plot time w1 w2 | Mshaft | wr | Mt1 Mt2 to {} size 8000x5000"
t0 = time.time()
r.do(fig.format(os.path.join(STATE, "whole.png")), timeout=120)
whole = time.time() - t0
check(os.path.exists(os.path.join(STATE, "whole.png")), "the uninterrupted render writes its file")
os.remove(os.path.join(STATE, "whole.png"))
r.mark()
r.send(fig.format(big) + "\r")
time.sleep(0.25)
t0 = time.time()
r.send("\x03")
check(r.read_until(f"interrupted: {big} was not written", timeout=20),
      f"Ctrl-C stops the render: {r.text()!r}")
check(r.read_until("stickslip> ", timeout=20), "the prompt comes back after the render")
took = time.time() - t0
limit = max(1.5, 0.5 * whole)
print(f"render: whole {whole:.2f} s, stopped after {took:.2f} s")
check(took < limit, f"the render stops within {limit:.2f} s of Ctrl-C (took {took:.2f} s; "
      f"the whole render {whole:.2f} s)")
check(not [f for f in os.listdir(STATE) if f.startswith("big.png")],
      f"no figure and no temporary file left: {os.listdir(STATE)}")
r.do("stats")  # the last line of the history, for the next session
# Ctrl-D exits with status 0.
r.send("\x04")
eq(r.wait(), 0, "Ctrl-D exits with 0")
hist = os.path.join(STATE, "stickslip", "history")
check(os.path.exists(hist), "history file written")
h = open(hist).read().splitlines()
check("show M0" in h and "run 500" in h and "stats" in h, f"history file holds the lines: {h}")

# A second session recalls the first one's lines; quit exits with 0.
r = Repl()
r.read_until("stickslip> ")
r.mark()
r.send("\x1b[A")
check(r.read_until("stats"), f"history across sessions: {r.text()!r}")
r.send("\x15")
r.send("quit\r")
eq(r.wait(), 0, "quit exits with 0")

# The history file is size-limited: 1500 old lines become the last 1000.
with open(hist, "w") as f:
    f.write("".join(f"echo {i}\n" for i in range(1500)))
r = Repl()
r.read_until("stickslip> ")
r.mark()
r.send("\x1b[A")
check(r.read_until("echo 1499"), f"the old history is read: {r.text()!r}")
r.send("\x15")
t = r.do("echo new")
r.send("\x04")
eq(r.wait(), 0, "Ctrl-D")
h = open(hist).read().splitlines()
eq((len(h), h[0], h[-1]), (1000, "echo 501", "echo new"), "history truncated to 1000 lines")
# A history that cannot be saved is said once, and the session goes on.
for state, why in [("/dev/null/state", "cannot create /dev/null/state/stickslip"),
                   (tempfile.mkdtemp(), "cannot write")]:
    if why == "cannot write":
        os.makedirs(os.path.join(state, "stickslip", "history"))  # a directory: unwritable
    r = Repl(env_extra={"XDG_STATE_HOME": state})
    r.read_until("stickslip> ")
    whole = r.text()
    for c in ["echo one", "echo two", "echo three"]:
        whole += r.do(c)
    r.send("quit\r")
    eq(r.wait(), 0, "quit")
    n = whole.count("the command history")
    check(why in whole, f"{state}: the failure is said ({why}): {whole!r}")
    check(n == 1, f"{state}: said once, not {n} times: {whole!r}")

# An 80-column terminal: every line of output fits (tables are shown in
# blocks of columns, long lines broken at blanks), and the files written are
# the same as from a script (only the terminal's view changes).
W80 = tempfile.mkdtemp()
cmds = ["help", "help sweep", "help plot", "help characteristic", "help fatigue",
        "characteristic to c.json", "equilibria to e.csv", "run 3", "stats", "limitcycle",
        "sweep M0 15000 16000 3 to s.csv", "show params", "show series", "fatigue", "events 3"]
os.chdir(W80)
r = Repl(cols=80)
r.read_until("stickslip> ")
wide = []
banner = r.text()
for c in cmds:
    t = r.do(c, timeout=60)
    # the progress line of the sweep is rewritten in place (\r): not a line
    lines = [l for l in t.splitlines() if "Ctrl-C stops" not in l]
    wide += [f"{c!r}: {len(l)}: {l}" for l in lines if len(l) > 80]
check(not wide, "at 80 columns every line fits:\n" + "\n".join(wide[:20]))
check(all(len(l) <= 80 for l in banner.splitlines()), f"the banner fits: {banner!r}")
t = r.do("sweep M0 15000 16000 3")
check(re.search(r"\n  M0 \[Nm\] +verdict", t) is not None,
      f"the sweep table continues in a second block that repeats M0: {t!r}")
r.send("quit\r")
eq(r.wait(), 0, "quit")
os.chdir("/")
S80 = tempfile.mkdtemp()
import subprocess
p = subprocess.run([EXE, "-q", "-e", "; ".join(c for c in cmds if not c.startswith("help"))],
                   cwd=S80, capture_output=True, env=dict(os.environ, XDG_STATE_HOME=STATE))
eq(p.returncode, 0, f"the same commands as a script ({p.stderr[-300:]!r})")
# Redirected, the tables keep one row per line however wide (for grep and
# awk; help syntax says so), the prose and the help listing fit 80 columns.
wide_piped = [l for l in p.stdout.decode().splitlines() if len(l) > 80]
check(wide_piped, "redirected output keeps its full-width tables")
p2 = subprocess.run([EXE, "-q", "-e", "help"], capture_output=True)
wide = [l for l in p2.stdout.decode().splitlines() if len(l) > 80]
check(not wide, f"help, redirected, fits 80 columns: {wide}")
for f in ["c.json", "e.csv", "s.csv"]:
    a = open(os.path.join(W80, f), "rb").read()
    b = open(os.path.join(S80, f), "rb").read()
    check(len(a) > 100 and a == b, f"{f}: written the same at an 80-column prompt and by a script")

# Progress (issue 25 item 13): a run longer than half a second draws one line
# on the terminal (what, how far, the time so far and left), cut to the
# terminal's width, and erases it; a short one draws nothing; piped output
# never carries one.  hmax = 2e-6 s makes `run 1` take a few seconds.
r = Repl(cols=80)
check(r.read_until("stickslip> "), "the prompt appears (progress)")
t = r.do("set hmax 2e-6")
check("warning: runs will be very slow: hmax = 2e-06 s" in t, f"set hmax warns: {t!r}")
r.mark()
t = r.do("run 0.005", timeout=30)  # 2500 steps: well under the second the line waits for
check(b"s simulated" not in r.buf, f"a short run shows no progress: {r.buf!r}")
r.mark()
t = r.do("run 1", timeout=60)
raw = r.buf.decode("utf-8", "replace")
lines = re.findall(r"\r(run: [^\r\x1b]*)\x1b\[K", raw)
check(lines and all(" of 1 s simulated (" in l and " so far" in l for l in lines),
      f"the run's progress line: {raw[:600]!r}")
check(any(re.search(r"about \d+ s left|under a second left", l) for l in lines),
      f"an estimate of the time left: {lines[-3:]!r}")
check(all(len(l) <= 79 for l in lines), f"the line fits 80 columns: {max(lines, key=len)!r}")
last = raw.rfind("s simulated")
check(last >= 0 and "\r\x1b[K" in raw[last:], f"the line is erased at the end: {raw[last:last + 200]!r}")
check("run 1 s: 1001 output points" in t or "output points" in t, f"the run's summary follows: {t[-300:]!r}")
# a run that crawls (the eps = 1e-300 sits at t = 0.0416 s) says so
# instead of an estimate, and Ctrl-C stops it
t = r.do("set hmax 0 friction regularised eps 1e-300")
check("may stall near zero slip" in t, f"eps = 1e-300 warns: {t!r}")
r.mark()
r.send("run 1\r")
check(r.read_until("no headway for", timeout=20), f"a crawling run: {r.text()[-400:]!r}")
r.send("\x03")
check(r.read_until("stickslip> ", timeout=20), f"Ctrl-C stops the crawling run: {r.text()[-300:]!r}")
check("marked partial" in r.text(), f"the crawled part is kept: {r.text()[-300:]!r}")
r.send("quit\r")
eq(r.wait(), 0, "quit (progress)")
# ... and the other commands that run long draw theirs (what, how far, the time so far and
# left) until Ctrl-C stops them: limitcycle, branch onset, report
r = Repl(cols=80)
check(r.read_until("stickslip> "), "the prompt appears (progress of the others)")
for setup, cmd, what in [("set hmax 2e-6", "limitcycle", "limitcycle: "),
                         ("set hmax 0", "branch onset M0 Km -14000 -12000 2", "branch onset: "),
                         ("set hmax 0", "report " + os.path.join(STATE, "prog"), "report: ")]:
    r.do(setup)
    r.mark()
    r.send(cmd + "\r")
    seen = r.read_until(" so far", timeout=30)
    if cmd.startswith("branch onset"):  # past the 3 s after which a crawl is named
        r.read_until("\x00", timeout=4)
    raw = r.buf.decode("utf-8", "replace")
    r.send("\x03")
    r.read_until("stickslip> ", timeout=60)
    lines = re.findall(r"\r(" + re.escape(what) + r"[^\r\x1b]*)\x1b\[K", raw)
    check(seen and lines and all(" so far" in l and len(l) <= 79 for l in lines),
          f"{cmd}: its progress line on the terminal: {raw[-400:]!r}")
    # a unit as coarse as a row of the onset (2 in all) moves in steps of seconds: no line
    # says that the command makes no headway while it works through one
    check(not any("no headway" in l for l in lines), f"{cmd}: no false 'no headway': {lines}")
r.send("quit\r")
eq(r.wait(), 0, "quit (progress of the others)")
p = subprocess.run([EXE, "-q", "-e", "set hmax 2e-6; run 1; stats"], capture_output=True,
                   env=dict(os.environ, XDG_STATE_HOME=STATE))
eq(p.returncode, 0, f"the same run piped: {p.stderr!r}")
check(b"s simulated (" not in p.stderr and b"\r" not in p.stderr and b"\x1b" not in p.stderr
      and b"\r" not in p.stdout, f"piped: no progress line: {p.stderr!r}")
check(b"set: warning: runs will be very slow: hmax = 2e-06 s" in p.stderr,
      f"piped: the warning is still printed: {p.stderr!r}")
# The settings of the issue that make a run take minutes, or forever, are
# named when set, with their cost ...
for cmd, want in [("set delta 0", "delta = 0 leaves the law's corner at s = b unsmoothed"),
                  ("set friction regularised eps 1e-300", "eps = 1e-300 m/s: the regularised law"),
                  ("set hmax 1e-9", "hmax = 1e-09 s: at least 1/hmax = 1e+09 steps per simulated "
                                    "second, about 1.39 h of computing")]:
    p = subprocess.run([EXE, "-q", "-e", cmd + "; show hmax"], capture_output=True,
                       env=dict(os.environ, XDG_STATE_HOME=STATE))
    err = p.stderr.decode()
    check(p.returncode == 0 and "warning: runs will be very slow" in err and want in err,
          f"{cmd} warns: {err!r}")
# ... not again when another parameter is set, and not for the defaults
p = subprocess.run([EXE, "-q", "-e", "set delta 0; set M0 17000; set delta 1e-7 hmax 1e-4"],
                   capture_output=True, env=dict(os.environ, XDG_STATE_HOME=STATE))
eq(p.stderr.decode().count("warning"), 1, f"one warning for one slow setting: {p.stderr!r}")
# ... and when a run starts (the run then stopped with Ctrl-C)
pr = subprocess.Popen([EXE, "-q", "-e", "set hmax 1e-9; run 1"], stdout=subprocess.PIPE,
                      stderr=subprocess.PIPE, env=dict(os.environ, XDG_STATE_HOME=STATE))
seen = b""
end = time.time() + 20
while time.time() < end and b"this run" not in seen:
    r_, _, _ = select.select([pr.stderr], [], [], 0.2)
    if r_:
        seen += os.read(pr.stderr.fileno(), 4096)
pr.send_signal(signal.SIGINT)
out_, err_ = pr.communicate(timeout=30)
seen += err_
check(b"run: warning: this run of 1 s will take about 1.39 h: hmax = 1e-09 s" in seen,
      f"run warns at the start: {seen!r}")
check(pr.returncode != 0 and b"interrupted" in seen, f"and Ctrl-C stops it: {pr.returncode} {seen!r}")
# At 60 columns prose is wrapped once, to the terminal: a paragraph filled
# to 80 columns is refilled, not broken twice into ragged pieces ("...Re < 0).
# Mt / is the / friction torque...").
r = Repl(cols=60)
r.read_until("stickslip> ")
for c, first in (("equilibria", "1 state, 0 stable"), ("help syntax", "Command names")):
    lines = [l.rstrip("\r") for l in r.do(c, timeout=30).splitlines()][1:-1]
    wide = [l for l in lines if len(l) > 60]
    check(not wide, f"{c} at 60 columns: every line fits: {wide}")
    i = next((k for k, l in enumerate(lines) if l.startswith(first)), None)
    check(i is not None, f"{c}: the paragraph {first!r} is there: {lines}")
    para = lines[i:] if i is not None else []
    ragged = [l for l in para[:-1] if len(l) < 45]
    check(len(para) >= 3 and not ragged, f"{c} at 60 columns: the paragraph refilled, no ragged line: {para}")
    check(all(l == l.rstrip() for l in lines), f"{c}: no line ends in a blank")
t = r.do("sweep M0 15000 16000 3", timeout=60)
check(re.search(r"\n  M0 \[Nm\]  states", t) is not None,
      f"a table's header after a wrapped line stays a line of its own: {t!r}")
t = r.do("set M0 x")
check("'x' is not a number" in t and t.index("'x' is not a number") < t.rindex("stickslip> "),
      f"an error at the 60-column prompt comes before the next prompt: {t!r}")
r.send("quit\r")
eq(r.wait(), 0, "quit at 60 columns")
done("test_pty")
