"""Golden images of the real `plot` commands on the paper's case (default
parameters): what a user gets from `plot time`, `phase`, `characteristic`,
`friction`, `sweep` and `map`, compared with tests/cli/golden-figures/NAME.png.

Tolerance, the same as the plotting layer's goldens (tests/plot/README.md):
a pixel differs when any of R, G, B differs by more than 24 (of 255); the
test fails when more than 0.1 % of the pixels differ.  A moved curve, a
changed limit cycle, a lost equilibrium marker or a new label fails; the
antialiasing noise of another cairo does not.  On failure the actual image
and a diff (differing pixels red) are written to
$SS_BUILD_ROOT/tests/cli/golden-figures-out/.

  SS_UPDATE_GOLDENS=1 python3 test_plot_golden.py EXE   rewrites the goldens
  (look at every changed image before committing it)."""
import os
import subprocess
import shutil
import sys
import tempfile

from sslib import ev, eq, check, done, SRC
import pngimg

CHANNEL_TOL = 24
PIXEL_FRACTION = 0.001
GOLD = os.path.join(SRC, "tests", "cli", "golden-figures")
OUT = os.path.join(os.environ.get("SS_BUILD_ROOT") or tempfile.mkdtemp(), "tests", "cli",
                   "golden-figures-out")
UPDATE = os.environ.get("SS_UPDATE_GOLDENS") == "1"
SIZE = "size 800x533"

# pango moves glyphs by a fraction of a pixel between minor versions (1.50 on
# Debian 12, 1.56 on Debian 13; see tests/plot/test_golden.c).  The goldens
# record the version they were drawn with; with another one the text's pixels
# may differ, so the limit is the share a figure's text can take (3%), which
# still fails a blank, garbled or missing curve (tens of percent).
def pango_version():
    try:
        v = subprocess.run(["pkg-config", "--modversion", "pango"], capture_output=True,
                           text=True, timeout=10).stdout.strip()
        return ".".join(v.split(".")[:2])
    except OSError:
        return "unknown"


PANGO = pango_version()
# a pango version may have its own set, golden-figures/pango-MAJOR.MINOR/ (made
# with SS_UPDATE_GOLDENS=1 SS_GOLDEN_PER_VERSION=1 on a system with it)
PER_VERSION = os.path.join(GOLD, "pango-" + PANGO)
if os.path.isdir(PER_VERSION) or (UPDATE and os.environ.get("SS_GOLDEN_PER_VERSION") == "1"):
    GOLD = PER_VERSION
VERSION_FILE = os.path.join(GOLD, "PANGO_VERSION")
GOLD_PANGO = open(VERSION_FILE).read().strip() if os.path.exists(VERSION_FILE) else PANGO
if not UPDATE and GOLD_PANGO != PANGO:
    PIXEL_FRACTION = 0.03
    print(f"note: goldens drawn with pango {GOLD_PANGO}, this is pango {PANGO}: "
          f"pixel limit {PIXEL_FRACTION:.0%}")

FIGS = [
    ("time", f"plot time w1 w2 | Mshaft to time.png {SIZE}"),
    ("time_window", f"plot time w1 w2 to time_window.png from 2 until 3 {SIZE}"),
    ("phase", f"plot phase w1 w2 to phase.png {SIZE}"),
    ("characteristic", f"plot characteristic to characteristic.png {SIZE}"),
    ("friction", f"plot friction to friction.png {SIZE}"),
]
SWEEP = [("sweep", f"plot sweep to sweep.png {SIZE}")]
MAP = [("map", f"plot map to map.png {SIZE}"), ("map_sigma", f"plot map to map_sigma.png sigma {SIZE}")]

d = tempfile.mkdtemp()
script = ("run 3; limitcycle; equilibria; " + "; ".join(c for _, c in FIGS) + "; "
          "sweep M0 14500 17500 7 transient 2 settle 1 series w1; " + "; ".join(c for _, c in SWEEP)
          + "; sweep M0 13000 18000 6 Km -20000 -2000 5; " + "; ".join(c for _, c in MAP))
rc, out, err = ev(script, cwd=d, timeout=600)
eq((rc, err), (0, ""), "the paper case's figures are drawn")

os.makedirs(OUT, exist_ok=True)
for name, _ in FIGS + SWEEP + MAP:
    got_path = os.path.join(d, name + ".png")
    gold_path = os.path.join(GOLD, name + ".png")
    if not os.path.exists(got_path):
        check(False, f"{name}: no figure written")
        continue
    if UPDATE:
        os.makedirs(GOLD, exist_ok=True)
        shutil.copy(got_path, gold_path)
        with open(VERSION_FILE, "w") as f:
            f.write(PANGO + "\n")
        print("wrote", gold_path)
        continue
    check(os.path.exists(gold_path), f"{name}: golden {gold_path}")
    if not os.path.exists(gold_path):
        continue
    got, want = pngimg.read(got_path), pngimg.read(gold_path)
    if (got[0], got[1]) != (want[0], want[1]):
        check(False, f"{name}: {got[0]}x{got[1]}, the golden is {want[0]}x{want[1]}")
        continue
    frac = pngimg.differ(got, want, CHANNEL_TOL)
    ok = frac <= PIXEL_FRACTION
    if not ok:
        actual = os.path.join(OUT, name + "-actual.png")
        shutil.copy(got_path, actual)
        w, h, ga = got
        _, _, wa = want
        rows = []
        for y in range(h):
            row = bytearray()
            for x in range(w):
                a, b = ga[y][3 * x:3 * x + 3], wa[y][3 * x:3 * x + 3]
                if max(abs(a[c] - b[c]) for c in range(3)) > CHANNEL_TOL:
                    row += b"\xff\x00\x00"
                else:
                    row += bytes(255 - (255 - v) // 4 for v in b)
            rows.append(bytes(row))
        diff = os.path.join(OUT, name + "-diff.png")
        pngimg.write(diff, (w, h, rows))
        print(f"{name}: {frac:.3%} of the pixels differ; see {actual} and {diff}")
    check(ok, f"{name}: {frac:.4%} of the pixels differ from the golden (limit "
              f"{PIXEL_FRACTION:.1%}, channel tolerance {CHANNEL_TOL})")
# Nothing is clipped at 640x480 either (a title wider than the axes used to
# run off the page): the 2-pixel border of every figure stays white.
small = tempfile.mkdtemp()
cmds = [c.replace(SIZE, "size 640x480") for _, c in FIGS + SWEEP + MAP]
rc, out, err = ev("run 3; limitcycle; equilibria; " + "; ".join(cmds[:len(FIGS)]) + "; "
                  "sweep M0 14500 17500 7 transient 2 settle 1 series w1; "
                  + "; ".join(cmds[len(FIGS):len(FIGS) + len(SWEEP)])
                  + "; sweep M0 13000 18000 6 Km -20000 -2000 5; set Q 60000 kr 5e5 k1 7e6 a 1.2 "
                  "c 5 u 3.5 r 0.6 v 2.5 Ip 300; " + "; ".join(cmds[len(FIGS) + len(SWEEP):])
                  + "; run 1; plot time w1 w2 to many_params.png size 640x480", cwd=small,
                  timeout=600)
eq((rc, err), (0, ""), "the figures at 640x480")
for name in [n for n, _ in FIGS + SWEEP + MAP] + ["many_params"]:
    p = os.path.join(small, name + ".png")
    if not os.path.exists(p):
        check(False, f"{name}: no 640x480 figure")
        continue
    w, h, rows = pngimg.read(p)
    border = [rows[y][3 * x:3 * x + 3] for y in (0, 1, h - 2, h - 1) for x in range(w)]
    border += [rows[y][3 * x:3 * x + 3] for y in range(h) for x in (0, 1, w - 2, w - 1)]
    inked = sum(1 for px in border if min(px) < 245)
    check(inked == 0, f"{name} at 640x480: {inked} border pixels drawn on (clipped); {p}")
done("cli_plot_golden")
