"""The HTML report in a real browser: headless Chromium (Debian package
chromium) opens the report of a session that wrote the same drawings as PNG
and as SVG or PDF, and takes a screenshot of every figure.  Each figure's
area must hold a picture (not blank), and every SVG or PDF figure must look
like the PNG of the same drawing, as must the PNG figures like their files.
Before the fix, inlined SVGs shared cairo's ids (glyph0-0, clip1, ...) and
the second one showed the first one's glyphs and clip paths; a PDF figure was
a line of text.

Comparison: the screenshot of a figure and the reference are box-filtered to
a quarter of their size (so the antialiasing of Chromium's and cairo's
rasterisers does not count), and at most 0.5 % of the pixels may differ by
more than 48 (of 255) in a channel: a right SVG differs in 0.01 % of them, the
garbled one in 2.9 %.  The screenshots are kept in $SS_BUILD_ROOT/tests/cli/
report-browser/ (or a temporary directory) for a person to look at."""
import json
import os
import re
import sys
import tempfile

from sslib import ev, eq, check, done
import browser
import pngimg

W, H = 960, 640   # figure size: the report's column is 960 px wide at this window
QUARTER = (W // 4, H // 4)
TOL, FRACTION = 48, 0.005

out_dir = os.path.join(os.environ.get("SS_BUILD_ROOT", ""), "tests", "cli", "report-browser") \
    if os.environ.get("SS_BUILD_ROOT") else tempfile.mkdtemp(prefix="ss-report-browser-")
os.makedirs(out_dir, exist_ok=True)

d = tempfile.mkdtemp()
size = f"size {W}x{H}"
# Pairs of the same drawing: (shown figure, PNG reference).  The plain PNG
# figures are compared with their own files.
cmds = ("run 3; "
        f"plot time w1 w2 to a.svg {size}; plot time w1 w2 to a.png {size}; "
        f"plot characteristic to b.svg {size}; plot characteristic to b.png {size}; "
        f"plot friction to c.pdf {size}; plot friction to c.png {size}; "
        f"plot phase w1 w2 to d.svg {size}; plot phase w1 w2 to d.png {size}; "
        "report r")
rc, out, err = ev(cmds, cwd=d, timeout=300)
eq(rc, 0, f"session with figures and report (stderr {err!r})")
figs = ["a.svg", "a.png", "b.svg", "b.png", "c.pdf", "c.png", "d.svg", "d.png"]
reference = {"a.svg": "a.png", "b.svg": "b.png", "c.pdf": "c.png", "d.svg": "d.png",
             "a.png": "a.png", "b.png": "b.png", "c.png": "c.png", "d.png": "d.png"}

html = open(os.path.join(d, "r.html"), encoding="utf-8").read()
md = open(os.path.join(d, "r.md"), encoding="utf-8").read()

# ---- the files themselves ----
ids = re.findall(r'\bid="([^"]*)"', html)
dups = sorted({i for i in ids if ids.count(i) > 1})
eq(dups, [], "no id occurs twice in the HTML")
check("[PDF figure" not in html, "the PDF figure is shown, not named")
eq(len(re.findall(r"<figure>\s*<img ", html)), len(figs), "every figure is an image in the HTML")
# The Markdown shows the PDF through a PNG of the same drawing, written
# beside the report, and links the PDF.
m = re.search(r"\[!\[Figure 5\]\(([^)]+\.png)\)\]\(c\.pdf\)", md)
check(m is not None, f"Markdown shows figure 5 (c.pdf) through a PNG and links the PDF:\n{md[-3000:]}")
if m:
    prev = os.path.join(d, m.group(1))
    check(os.path.exists(prev), f"the PNG of the PDF figure exists: {prev}")
    if os.path.exists(prev):
        a, b = pngimg.read(prev), pngimg.read(os.path.join(d, "c.png"))
        eq((a[0], a[1]), (b[0], b[1]), "the PDF figure's PNG has the figure's size")
        if (a[0], a[1]) == (b[0], b[1]):
            f = pngimg.differ(a, b, 24)
            check(f <= 0.001, f"the PDF figure's PNG is the drawing of c.png ({f:.4%} differ)")

# ---- the page in Chromium ----
with browser.Browser() as br:
    br.open("file://" + os.path.join(d, "r.html"), width=1000, height=800)
    rects = br.eval("""JSON.stringify([...document.querySelectorAll('figure img')].map(e => {
        const r = e.getBoundingClientRect();
        return [r.left + scrollX, r.top + scrollY, r.width, r.height,
                e.complete && e.naturalWidth > 0]; }))""")
    rects = json.loads(rects)
    eq(len(rects), len(figs), "figures in the page")
    shots = []
    for i, r in enumerate(rects):
        x, y, w, h, loaded = r
        check(loaded, f"figure {i + 1} ({figs[i]}): the browser decoded the image")
        check(abs(w - W) < 1 and abs(h - H) < 1,
              f"figure {i + 1} ({figs[i]}) is shown at {W}x{H} (got {w}x{h})")
        p = os.path.join(out_dir, f"figure{i + 1}-{figs[i].replace('.', '-')}.png")
        with open(p, "wb") as f:
            f.write(br.screenshot(x, y, W, H))
        shots.append(p)

_quarters = {}


def quarter(name):
    """A reference PNG and its quarter-size box filter, each read once."""
    if name not in _quarters:
        img = pngimg.read(os.path.join(d, name))
        _quarters[name] = img, pngimg.scale(img, *QUARTER)
    return _quarters[name]


for i, p in enumerate(shots):
    name = figs[i] if i < len(figs) else "?"
    shot = pngimg.read(p)
    inked, colours = pngimg.ink(shot), pngimg.distinct_colours(shot)
    check(inked > 0.02 and colours > 100,
          f"figure {i + 1} ({name}) is not blank: {inked:.1%} inked, {colours} colours ({p})")
    ref, ref4 = quarter(reference[name])
    if (ref[0], ref[1]) != (shot[0], shot[1]):
        check(False, f"reference {reference[name]} is {ref[0]}x{ref[1]}")
        continue
    shot4 = pngimg.scale(shot, *QUARTER)
    f = pngimg.differ(shot4, ref4, TOL)
    check(f <= FRACTION, f"figure {i + 1} ({name}) in the page looks like {reference[name]}: "
          f"{f:.3%} of the pixels differ (at most {FRACTION:.1%}; screenshot {p})")
    # And unlike a different drawing (the comparison can tell them apart).
    other, other4 = quarter("b.png" if reference[name] != "b.png" else "a.png")
    g = pngimg.differ(shot4, other4, TOL)
    check(g > 0.05, f"figure {i + 1} ({name}) differs from another drawing ({g:.3%})")

print("screenshots in", out_dir)
done("cli_report_browser")
