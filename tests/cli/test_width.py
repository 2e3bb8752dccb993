"""Output through a pipe fits 80 columns (issue 25 item 15): every command that prints a
table or prose, run with its output redirected, writes no line wider than 80 columns,
except the rows of a table that is wider (one row per line, for grep and awk), and such a
table is followed by a line that says so.  Prose is filled to 80 columns (cmd_say), help's
usage lines go on under their first word, broken between the [...] groups.  Before, lines
reached 190 columns (a sweep's stability boundary) with no word about it."""
import re

from sslib import check, done, ev

WIDTH = 80
NOTE = re.compile(r"^\s*\((\d+) columns wide: a row per line when not at a terminal, for grep "
                  r"and awk\)$")

COMMANDS = [
    "show", "show params", "show series", "show M0", "friction", "characteristic",
    "equilibria", "set M0 17000; equilibria", "run 1; show run", "run 2; limitcycle",
    "run 5; fatigue run", "run 2; limitcycle; fatigue cycle",
    "sweep M0 15000 15300 3", "sweep M0 15000 15300 3 transient 1",
    "sweep M0 14000 15000 3 Km -12000 -14000 2",
    "sweep M0 15000 15300 2 follow both transient 0.3",
    "basin w1 3 4 2 w2 3 4 2 transient 0.2", "control 15300 T 2",
    "branch steady M0 14000 16000", "branch hopf M0 Km -12000 -10000 2",
    "run 3; limitcycle; branch cycle M0 15250 points 5",
    "drive list", "drive show", "version", "help", "help syntax",
    "sweep M0 15000 16000 2 shard 1/2",
]


def wide_lines(text):
    """The lines wider than WIDTH that no table note covers."""
    lines = text.splitlines()
    covered = set()
    for i, l in enumerate(lines):
        m = NOTE.match(l)
        if not m:
            continue
        check(len(l) <= WIDTH, f"the note itself fits: {l!r}")
        # the table above it: the indented lines back to the line before it
        j = i - 1
        while j >= 0 and lines[j].startswith("  ") and not NOTE.match(lines[j]):
            covered.add(j)
            j -= 1
        widest = max((len(lines[k]) for k in covered if k < i), default=0)
        check(widest <= int(m.group(1)), f"the note's width {m.group(1)} holds its rows ({widest})")
    return [(len(l), l) for i, l in enumerate(lines) if len(l) > WIDTH and i not in covered]


def cmd_names():
    rc, out, err = ev("help")
    return sorted({l.split()[0] for l in out.splitlines()[1:] if re.match(r"^  [a-z]", l)})


for c in COMMANDS + [f"help {n}" for n in cmd_names()]:
    rc, out, err = ev(c, timeout=120)
    check(rc == 0, f"{c}: runs ({err[-300:]!r})")
    for n, l in wide_lines(out) + wide_lines(err):
        check(False, f"{c}: a line of {n} columns through a pipe: {l!r}")

# a table wider than 80 columns keeps its rows whole, and says why
rc, out, err = ev("sweep M0 15000 15300 3 transient 1")
rows = [l for l in out.splitlines() if re.match(r"^\s+15150\.0\s", l)]
check(len(rows) == 1 and len(rows[0]) > WIDTH and "0.02099" in rows[0],
      f"a sweep's row stays one line with its period: {rows}")
check(any(NOTE.match(l) for l in out.splitlines()), "and the note says why")
done("test_width")
