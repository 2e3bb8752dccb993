"""The figure commands (src/cmd/cmd_plot.c) through the real program: each
sub-command writes the format its extension names, with the requested size;
the text drawn (axis labels, legends) is read back from the PDF; the stick
phases of a paper run are shaded once per phase; errors name the value, write
no file and leave the session as it was; the figures are recorded with
captions (plot list) and replayed by save.

Cairo draws SVG text as glyph outlines (<use> of <symbol>), so an SVG has no
<text> elements to read: the words are checked in the PDF, whose strings
cairo writes with a WinAnsi or ToUnicode encoding; the SVG is checked for
well-formed XML, its page size and the shaded spans."""
import os
import re
import shutil
import stat
import struct
import tempfile
import xml.etree.ElementTree as ET
import zlib

from sslib import run, ev, eq, check, first_line, done

SVG = "{http://www.w3.org/2000/svg}"
WORK = tempfile.mkdtemp(prefix="ss_plot_")


def path(name):
    return os.path.join(WORK, name)


# Under the sanitizers LeakSanitizer reports the suppressions it used on
# stderr; these tests want stderr to hold the program's messages only.
ENV = {"LSAN_OPTIONS": (os.environ.get("LSAN_OPTIONS", "") + ":print_suppressions=0").lstrip(":")}


def sh(cmds, *extra):
    """Runs `stickslip -q CMDS` in the scratch directory."""
    return run("-q", *extra, "-e", cmds, cwd=WORK, env=ENV)


def png_size(p):
    with open(p, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


# ---- Reading the text of a cairo PDF ---------------------------------------------

def _objects(data):
    objs = {}
    for m in re.finditer(rb"(\d+) 0 obj\s*(.*?)endobj", data, re.S):
        objs[int(m.group(1))] = m.group(2)
    return objs


def _stream(obj):
    m = re.search(rb"stream\r?\n(.*?)endstream", obj, re.S)
    if not m:
        return None
    raw = m.group(1)
    if b"/FlateDecode" in obj:  # the data may end in \r: zlib finds its own end before the EOL
        return zlib.decompressobj().decompress(raw)
    return re.sub(rb"\r?\n\Z", b"", raw)


def _cmap(text):
    """code (int) -> unicode text from a ToUnicode CMap."""
    out = {}
    for blk in re.findall(rb"beginbfchar(.*?)endbfchar", text, re.S):
        for a, b in re.findall(rb"<([0-9a-fA-F]+)>\s*<([0-9a-fA-F]+)>", blk):
            out[int(a, 16)] = bytes.fromhex(b.decode()).decode("utf-16-be")
    for blk in re.findall(rb"beginbfrange(.*?)endbfrange", text, re.S):
        for a, b, c in re.findall(rb"<([0-9a-fA-F]+)>\s*<([0-9a-fA-F]+)>\s*<([0-9a-fA-F]+)>", blk):
            lo, hi, start = int(a, 16), int(b, 16), int(c, 16)
            for k in range(lo, hi + 1):
                out[k] = chr(start + k - lo)
    return out


def _literal(s):
    """The bytes of a PDF literal string body (escapes resolved)."""
    out, i = bytearray(), 0
    while i < len(s):
        c = s[i]
        if c == 0x5C and i + 1 < len(s):
            n = s[i + 1]
            if n in b"01234567":
                j = i + 1
                while j < len(s) and j < i + 4 and s[j] in b"01234567":
                    j += 1
                out.append(int(s[i + 1:j], 8) & 255)
                i = j
                continue
            out.append({ord("n"): 10, ord("r"): 13, ord("t"): 9}.get(n, n))
            i += 2
            continue
        out.append(c)
        i += 1
    return bytes(out)


TOKEN = re.compile(rb"/ActualText\s*<([0-9a-fA-F]*)>|EMC|/([A-Za-z0-9_.+-]+)\s+[\d.]+\s+Tf|\((?:\\.|[^\\)])*\)|<[0-9a-fA-F]*>|"
                   rb"-?\d+\.?\d*(?=[^\d.])|TJ|Tj|ET")


def pdf_text(p):
    """The text of every page, in drawing order, one show operation after
    another (a space between separate text objects)."""
    data = open(p, "rb").read()
    objs = _objects(data)
    # font resource name -> (ToUnicode map or None for simple fonts)
    fonts = {}
    for o in objs.values():
        m = re.search(rb"/Font\s*<<(.*?)>>", o, re.S)
        if m and b"/Type /Font" not in o:
            for name, ref in re.findall(rb"/([A-Za-z0-9_.+-]+)\s+(\d+) 0 R", m.group(1)):
                fo = objs.get(int(ref), b"")
                tu = re.search(rb"/ToUnicode\s+(\d+) 0 R", fo)
                fonts[name] = _cmap(_stream(objs[int(tu.group(1))])) if tu else None
    words = []
    for o in objs.values():
        if b"/Length" not in o:
            continue
        try:
            content = _stream(o)
        except zlib.error:
            continue
        if not content or b"BT" not in content:
            continue
        cur = None
        actual = False  # inside a span whose ActualText replaces the glyphs (ligatures)
        for m in TOKEN.finditer(content):
            tok = m.group(0)
            if m.group(1) is not None:
                words.append(bytes.fromhex(m.group(1).decode()).decode("utf-16"))
                actual = True
            elif tok == b"EMC":
                actual = False
            elif actual:
                continue
            elif m.group(2):
                cur = fonts.get(m.group(2))
            elif tok.startswith(b"("):
                words.append(_literal(tok[1:-1]).decode("cp1252", "replace"))
            elif tok.startswith(b"<"):
                h = tok[1:-1]
                codes = [int(h[i:i + 4], 16) for i in range(0, len(h), 4)] if cur else []
                words.append("".join((cur or {}).get(c, "?") for c in codes))
            elif tok == b"ET":
                words.append(" ")
            elif tok not in (b"TJ", b"Tj"):
                try:
                    if float(tok) < -200:  # a wide gap inside a TJ array
                        words.append(" ")
                except ValueError:
                    pass
    return "".join(words)


def pdf_plain(p):
    """The PDF's bytes, followed by the decompressed object streams: cairo
    1.18 (Debian 13) keeps the page dictionaries in /ObjStm streams, 1.16
    (Debian 12) writes them as plain objects."""
    data = open(p, "rb").read()
    extra = [_stream(o) or b"" for o in _objects(data).values() if b"/ObjStm" in o]
    return data + b"\n".join(extra)


def pdf_pages(p):
    return len(re.findall(rb"/Type\s*/Page[^s]", pdf_plain(p)))


def svg_root(p):
    try:
        return ET.parse(p).getroot()
    except ET.ParseError as e:
        check(False, f"{p}: not well-formed XML: {e}")
        return None


def svg_fills(p):
    """(fill colour, opacity) -> count of filled, translucent paths."""
    out = {}
    root = svg_root(p)
    if root is None:
        return out
    for el in root.iter(SVG + "path"):
        # cairo 1.16 writes style="fill:rgb(..);fill-opacity:..", 1.18
        # attributes fill="rgb(.., .., ..)" fill-opacity="..".
        st = el.get("style", "")
        m = re.search(r"fill:(rgb\([^)]*\));fill-opacity:([\d.]+)", st)
        if m:
            colour, opacity = m.group(1), m.group(2)
        elif el.get("fill", "").startswith("rgb(") and el.get("fill-opacity"):
            colour, opacity = el.get("fill"), el.get("fill-opacity")
        else:
            continue
        key = (colour.replace(" ", ""), float(opacity))
        out[key] = out.get(key, 0) + 1
    return out


BLUE = "rgb(0%,44.705882%,69.803922%)"        # #0072B2, wheel 1
VERMILLION = "rgb(83.529412%,36.862745%,0%)"  # #D55E00, wheel 2
GREY = "rgb(49.803922%,49.803922%,49.803922%)"  # #7F7F7F, both wheels


def clean():
    for f in os.listdir(WORK):
        fp = path(f)
        if os.path.isdir(fp) and not os.path.islink(fp):
            os.chmod(fp, 0o755)
            shutil.rmtree(fp)
        else:
            os.remove(fp)


# ---- Every sub-command writes its format ----------------------------------------------

# A 10 s paper run (Figs 6-10), all figures in one session.
rc, out, err = run("-e", "run 10", "-e",
                   "plot time w1 w2 | twist to fig6.png; "
                   "plot time w1 w2 to fig6s.png size 900x600; "
                   "plot time wr to fig8.png size 640x480 dpi 96; "
                   "plot phase w1 twist to fig9.png size 1000x1000; "
                   "plot phase wr rtwist to fig10.pdf; "
                   "plot characteristic to fig5.svg; "
                   "plot characteristic to fig5.pdf; "
                   "plot friction to fig4.pdf; "
                   "plot friction to fig4z.png range -0.02 0.1; "
                   "plot time w1 to x.svg; plot time w1 to x.pdf", cwd=WORK, env=ENV)
eq((rc, err), (0, ""), "paper figures: status and no message")
m = re.search(r"wheel 1: (\d+) stick, (\d+) break-away.*final mode (\w+)", out)
check(m is not None, f"run summary gives the stick count: {out!r}")
for name, size in [("fig6.png", (1200, 800)), ("fig6s.png", (900, 600)), ("fig8.png", (640, 480)),
                   ("fig9.png", (1000, 1000)), ("fig4z.png", (1200, 800))]:
    eq(png_size(path(name)), size, f"{name}: PNG of the requested size (IHDR)")
    check(f"wrote {name} ({size[0]} x {size[1]} px)\n" in out, f"{name}: the wrote line: {out!r}")

# PDFs: one page, the axis labels and legends as text.
for name in ["fig10.pdf", "fig5.pdf", "fig4.pdf", "x.pdf"]:
    with open(path(name), "rb") as f:
        check(f.read(5) == b"%PDF-", f"{name}: starts with %PDF")
    eq(pdf_pages(path(name)), 1, f"{name}: one page")
    data = pdf_plain(path(name))
    check(re.search(rb"/MediaBox\s*\[\s*0 0 576 384\s*\]", data) is not None, f"{name}: 1200x800 px at 150 dpi is 576x384 pt")
    check(f"wrote {name} (576 x 384 pt, 1200 x 800 px at 150 dpi)\n" in out,
          f"{name}: the wrote line gives the page in pt: {out!r}")
text = pdf_text(path("x.pdf"))
for want in ["t (s)", "(rad/s)", "wheel 1 stuck", "wheel 2 stuck", "15300 Nm", "10000 Nms/rad"]:
    check(want in text, f"x.pdf: text {want!r} in {text!r}")
text = pdf_text(path("fig10.pdf"))
for want in ["(rad/s)", "(rad)", "transient from t = 0 s", "last fifth", "start, t = 0 s"]:
    check(want in text, f"fig10.pdf: text {want!r} in {text!r}")
text = pdf_text(path("fig5.pdf"))
for want in ["(rad/s)", "(Nm)", "M (3.236; 25231): maximum, adhesion limit",
             "I (3.314; 22222): inflection point", "R (3.200; 27878)", "tangent at I (slope",
             "49483 Nms/rad", "line RM (k", "73792", "motor line, M", "15300 Nm",
             "unstable equilibrium", "v/r"]:
    check(want in text, f"fig5.pdf: text {want!r} in {text!r}")
text = pdf_text(path("fig4.pdf"))
for want in ["friction coefficient", "slip velocity s = r", "(m/s)", "maximum", "0.492",
             "odd extension", "set-valued"]:
    check(want in text, f"fig4.pdf: text {want!r} in {text!r}")

# SVG: well-formed, the page of the size asked.
root = svg_root(path("fig5.svg"))
check(root is not None and root.tag == SVG + "svg", "fig5.svg: an <svg> root")
if root is not None:
    eq((root.get("width"), root.get("height")), ("576pt", "384pt"), "fig5.svg: page size")
    check(sum(1 for _ in root.iter(SVG + "use")) > 100, "fig5.svg: text drawn (glyphs)")

# The stick phases: one shaded span per stick phase of each wheel, plus the
# legend's swatch; the count follows the event log.
if m:
    n1 = int(m.group(1)) + 1 - (1 if m.group(3) == "stuck" else 0)  # starts stuck (rolling)
    fills = svg_fills(path("x.svg"))
    spans1 = sum(c for (col, op), c in fills.items() if col == BLUE and op < 1)
    spans2 = sum(c for (col, op), c in fills.items() if col == VERMILLION and op < 1)
    # a phase of wheel 1 that wheel 2's phase overlaps is shaded in pieces: blue
    # where wheel 1 sticks alone, grey where both stick (tests/plot: each
    # wheel's shaded time is its stuck time)
    grey = sum(c for (col, op), c in fills.items() if col == GREY and op < 1)
    check(n1 + 1 <= spans1 <= 2 * n1 + grey + 1 and grey >= 1,
          f"x.svg: wheel 1's {n1} stick phases in {spans1 - 1} pieces (+1 legend swatch) beside "
          f"{grey - 1} grey spans where both wheels stick")
    check(spans2 > 1, f"x.svg: wheel 2 stick spans drawn ({spans2})")
    check(len(set(op for (col, op) in fills if col in (BLUE, VERMILLION))) == 1,
          f"x.svg: one opacity for the spans: {fills}")

# A limit cycle analysed for this run is emphasised (else the last fifth).
rc, out, err = sh("run 3; limitcycle; plot phase w1 twist to lc.pdf; set M0 17000; run 1; "
                  "plot phase w1 twist to l5.pdf; plot list")
eq((rc, err), (0, ""), "phase with a limit cycle: status")
text = pdf_text(path("lc.pdf"))
check("limit cycle, T = 0.16582 s (stable" in text and "last fifth" not in text,
      f"lc.pdf legend: {text!r}")
check("the periodic orbit computed by limitcycle (shooting, period 0.16582 s, stable)" in out,
      f"lc.pdf caption: {out!r}")
text = pdf_text(path("l5.pdf"))
check("last fifth, t \u2265 0.8 s (no cycle computed)" in text, f"l5.pdf legend: {text!r}")

# Regularised friction: no stick phases to shade, and the title says so.
rc, out, err = sh("set friction regularised v 3; run 0.2; plot time w1 s1 to r.pdf; plot list")
eq((rc, err), (0, ""), "regularised run: status")
text = pdf_text(path("r.pdf")).replace("\xa0", " ")  # the title keeps "v = 3 m/s" on one line
check("friction = regularised" in text and "v = 3 m/s" in text and "stuck" not in text,
      f"r.pdf: parameters in the title, no stick legend: {text!r}")
check("(rad/s)" in text and "(m/s)" in text, f"r.pdf: mixed units labelled each: {text!r}")
check("regularised friction (no stick phases)" in out, f"regularised caption: {out!r}")

# The characteristic for another speed: the range follows the construction
# (v/r = 16 rad/s) and the axes are drawn (a range whose last tick falls just
# inside its end used to leave an empty picture: see nice_range in cmd_plot.c).
for v, want in [("6", ["9.60", "M (9.636; 25231)"]), ("10", ["16.00", "16.40", "M (16.036; 25231)"])]:
    rc, out, err = sh(f"set v {v}; plot characteristic to v{v}.pdf")
    text = pdf_text(path(f"v{v}.pdf"))
    check(rc == 0 and all(w in text for w in want), f"v = {v}: ticks and M drawn: {text!r}")

# A window of the run and a title.
rc, out, err = sh("run 2; plot time w1 to w.pdf from 0.5 until 1 title 'Fig. 6 (detail)'; "
                  "plot list")
eq((rc, err), (0, ""), "from/until/title: status")
text = pdf_text(path("w.pdf"))
check("Fig. 6 (detail)" in text and "0.5" in text and "1.0" in text,
      f"window 0.5..1 s and the title: {text!r}")
check("t = 0.5 to 1 s" in out, f"the caption gives the window: {out!r}")
# Markup in a title is used; text that is not valid markup is shown as typed.
rc, out, err = sh("run 0.1; plot time w1 to m1.pdf title 'M<sub>0</sub> & K'")
eq((rc, err), (0, ""), "a title that is not markup: status")
check("M<sub>0</sub> & K" in pdf_text(path("m1.pdf")), "the title as typed")
# An empty title removes it.
rc, out, err = sh("run 0.1; plot time w1 to m2.pdf title ''")
check(rc == 0 and "15300 Nm" not in pdf_text(path("m2.pdf")), "title '' removes the title")
clean()

# ---- Errors: message, no file, state unchanged -----------------------------------------

CASES = [
    ("plot time w1 to a.png", "-e:1: plot: no run yet: use run T first (e.g. run 10)"),
    ("plot phase w1 twist to a.png", "-e:1: plot: no run yet: use run T first (e.g. run 10)"),
    ("run 0.05; plot time w9 to a.png",
     "-e:1: plot: unknown series 'w9': did you mean w1? (show series lists them)"),
    ("run 0.05; plot phase w1 twistt to a.png",
     "-e:1: plot: unknown series 'twistt': did you mean twist? (show series lists them)"),
    ("run 0.05; plot time w1 to x.txt",
     "-e:1: plot: 'x.txt': unknown figure format '.txt': the file name must end in .png, .svg or .pdf"),
    ("run 0.05; plot time w1 to fig",
     "-e:1: plot: 'fig' has no extension: the file name must end in .png, .svg or .pdf"),
    # without `to FILE` a figure for the terminal (tests/cli/test_termimg.py)
    ("run 0.05; plot time w1 display", "-e:1: plot: display shows a written file too: without "
     "`to FILE` the figure is shown anyway"),
    ("plot characteristic w1", "-e:1: plot characteristic takes no series: `plot "
     "characteristic to FILE`"),
    ("run 0.05; plot time w1 title", "-e:1: plot: option title needs a text (quote it), e.g. "
     "title 'Fig. 6' or title ''"),
    ("run 0.05; plot time w1; plot save a.txt", "-e:1: plot: 'a.txt': unknown figure format "
     "'.txt': the file name must end in .png, .svg or .pdf"),
    ("run 0.05; plot time w1 to", "-e:1: plot: missing the file name after `to` (a .png, .svg or .pdf)"),
    ("run 0.05; plot time to a.png", "-e:1: plot: missing SERIES: name at least one (show series "
     "lists them), e.g. plot time w1 w2 to fig6.png"),
    ("run 0.05; plot time w1 | | w2 to a.png", "-e:1: plot: `|` must stand between series: an empty panel"),
    ("run 0.05; plot time w1 to /nonexistent/dir/a.png",
     "-e:1: plot: cannot create '/nonexistent/dir/a.png': No such file or directory"),
    ("run 0.05; plot time w1 to a.png size 10x10",
     "-e:1: plot: size 10 x 10 px is out of range: use 16 to 20000 each"),
    ("run 0.05; plot time w1 to a.png size big",
     "-e:1: plot: size 'big': expected WIDTHxHEIGHT in pixels, e.g. 1200x800"),
    ("run 0.05; plot time w1 to a.png dpi 0", "-e:1: plot: dpi = 0 is out of range: use 10 to 2400"),
    ("run 0.05; plot time w1 to a.png colour red", "-e:1: plot: unknown option 'colour' after the "
     "file name: accepted size, dpi, from, until, title, display, xrange, yrange, log, grid, xlabel, ylabel, legend"),
    ("run 0.05; plot time w1 to a.png from 5", "-e:1: plot: from 5 s: outside the last run (0 to 0.05 s)"),
    ("plot friction to a.png range 1 0", "-e:1: plot: range 1 0: LO must be below HI"),
    ("plot sweep to a.png", "-e:1: plot: no sweep yet: use sweep first (help sweep)"),
    ("plot map to a.png", "-e:1: plot: no sweep yet: use sweep first (help sweep)"),
    ("plot fit to a.png", "-e:1: plot: no fit yet: fit law ... or fit PARAM... to FILE.csv first"),
    ("plot", "-e:1: plot: missing what to plot: time, phase, characteristic, friction, sweep, map, "
     "branch, multipliers, onset, basin, fit, data, save or list; usage: plot time|phase|characteristic|friction|sweep|map|branch|multipliers|onset|basin|fit|data|save|list ... [to FILE] [options]"),
    ("plot tiem w1 to a.png", "-e:1: plot: unknown figure 'tiem': did you mean time? (accepted time, "
     "phase, characteristic, friction, sweep, map, branch, multipliers, onset, basin, fit, data, save, list)"),
    ("plot w1 to a.png", "-e:1: plot: 'w1' is a series: say what kind of figure first, e.g. plot "
     "time w1 to fig.png"),
]
for cmds, want in CASES:
    rc, out, err = sh(cmds)
    eq(rc, 1, f"{cmds!r}: exit status")
    eq(first_line(err), want, f"{cmds!r}: message")
    eq(sorted(os.listdir(WORK)), [], f"{cmds!r}: no file left behind")
    # State unchanged: the figure list and the parameters survive the error.
    rc, out, err = sh("set M0 12345; plot friction to ok.png\n" + cmds + "\nplot list\nshow M0", "-k")
    check("M0 = 12345 Nm" in out, f"{cmds!r}: M0 kept after the error: {out!r}")
    check(out.startswith("1. ok.png [friction]\n") and "\n2. " not in out,
          f"{cmds!r}: the figure list unchanged: {out!r}")
    eq(sorted(os.listdir(WORK)), ["ok.png"], f"{cmds!r}: only the good figure written")
    clean()

# The caret points at the file name when the file is at fault.
rc, out, err = run("-q", "-e", "run 0.05", "-e", "plot time w1 to x.txt", cwd=WORK, env=ENV)
eq(err.splitlines()[1:], ["  plot time w1 to x.txt", "                  ^"], "caret under x.txt")

# Unwritable places: a directory without write permission (unless root, who
# may write anyway), a file used as a directory, a directory as the target.
os.mkdir(path("ro"))
os.chmod(path("ro"), stat.S_IRUSR | stat.S_IXUSR)
if os.geteuid() != 0:
    rc, out, err = sh("run 0.05; plot time w1 to ro/a.png")
    eq(rc, 1, "read-only directory: status")
    check(first_line(err).startswith("-e:1: plot: cannot create 'ro/a.png': Permission denied"),
          f"read-only directory: message {err!r}")
    eq(os.listdir(path("ro")), [], "read-only directory: nothing written")
os.chmod(path("ro"), 0o755)
open(path("afile"), "w").close()
rc, out, err = sh("run 0.05; plot time w1 to afile/a.png")
eq(first_line(err), "-e:1: plot: cannot create 'afile/a.png': Not a directory", "file as directory")
os.mkdir(path("d.png"))
rc, out, err = sh("run 0.05; plot time w1 to d.png")
eq(first_line(err), "-e:1: plot: cannot write 'd.png': it is a directory", "directory as target")
# An existing figure is not damaged by a failed write.
rc, out, err = sh("run 0.05; plot time w1 to keep.png size 600x400")
before = open(path("keep.png"), "rb").read()
rc, out, err = sh("run 0.05; plot time w1 to keep.png size 600x400 dpi 9")
eq(rc, 1, "bad dpi on an existing file: status")
eq(open(path("keep.png"), "rb").read(), before, "the existing figure is untouched")
clean()

# ---- The figure list and save ------------------------------------------------------

rc, out, err = sh("run 1; plot time w1 w2 to a.png; plot characteristic to b.svg; plot list")
eq((rc, err), (0, ""), "plot list: status")
lines = out.splitlines()
check(len(lines) == 4 and lines[0] == "1. a.png [time]" and lines[2] == "2. b.svg [characteristic]",
      f"plot list: two figures: {out!r}")
check("angular velocity of wheel 1 (w1, rad/s)" in out and "M0 = 15300 Nm" in out
      and "Km = -10000 Nms/rad" in out and "stick phases shaded" in out,
      f"the time caption says what and with which parameters: {out!r}")
check("maximum M (3.2359 rad/s, 25231 Nm)" in out, f"the characteristic caption: {out!r}")
rc, out, err = sh("plot list")
eq(out, "no figures written yet\n", "plot list in a fresh session")
# The same file again replaces its entry.
rc, out, err = sh("plot friction to a.png; set M0 17000; plot characteristic to a.png; plot list")
check(out.startswith("1. a.png [characteristic]") and "\n2. " not in out, f"same file: {out!r}")
check("M0 = 17000 Nm" in out, f"the caption follows the parameters: {out!r}")

# save replays the figures after the run they come from.
rc, out, err = sh("set M0 17000; run 1; plot time w1 to a.png; plot friction to f.svg; save s.ss")
eq(rc, 0, "save after figures: status")
saved = open(path("s.ss")).read()
check(re.search(r"set M0 17000\n(.*\n)*run 1\nplot time w1 to a\.png\nplot friction to f\.svg\n",
                saved) is not None, f"saved script: {saved}")
clean()
with open(path("s.ss"), "w") as f:
    f.write(saved)
rc, out, err = run("-q", "s.ss", cwd=WORK, env=ENV)
eq((rc, err), (0, ""), "replaying the saved script")
check(png_size(path("a.png")) == (1200, 800) and os.path.exists(path("f.svg")),
      "the replay redraws the figures")
# A figure of an earlier run is replayed after that run, and the later run
# after it: the replay draws both figures from the runs they were drawn from.
rc, out, err = sh("run 0.5; plot time w1 to a.png; run 1; plot time w2 to b.png; save s.ss")
saved = open(path("s.ss")).read()
check("\nrun 0.5\nplot time w1 to a.png\nrun 1\nplot time w2 to b.png\n" in saved,
      f"each figure after its own run: {saved}")
with open(path("a.png"), "rb") as f:
    a_before = f.read()
os.remove(path("a.png"))
rc, out, err = run("-q", "s.ss", cwd=WORK, env=ENV)
eq((rc, err), (0, ""), "replaying run, plot, run, plot")
with open(path("a.png"), "rb") as f:
    check(f.read() == a_before, "the replayed figure of the earlier run is identical")
# One slot per file: a file drawn twice is replayed once, as drawn last; the
# figures that do not depend on the run are replayed whatever the run.
rc, out, err = sh("run 0.5; plot time w1 to a.png; plot friction to a.png; run 1; "
                  "plot characteristic to c.png; save s.ss")
saved = open(path("s.ss")).read()
check(saved.count("to a.png") == 1 and "\nplot friction to a.png\n" in saved
      and "\nplot characteristic to c.png\n" in saved, f"one slot per file: {saved}")
# At most 6 figures are remembered (the latest), so other commands keep theirs.
rc, out, err = sh("run 0.2; " + "; ".join(f"plot friction to f{i}.png" for i in range(9)) +
                  "; save s.ss")
saved = open(path("s.ss")).read()
eq([f"f{i}.png" in saved for i in range(9)], [False] * 3 + [True] * 6, "the latest 6 figures")
check("\nrun 0.2\n" in saved, f"the run kept its slot: {saved}")
clean()

# Prefixes of the sub-commands work, and help documents them.
rc, out, err = sh("run 0.05; plot ti w1 to a.png; plot char to b.png; plot fr to c.png")
eq((rc, err), (0, ""), "sub-command prefixes")
rc, out, err = ev("help plot", env=ENV)
for want in ["plot time SERIES...", "plot phase X Y", "plot characteristic", "plot friction",
             "plot sweep", "plot map", "plot list", "Example:"]:
    check(want in out, f"help plot mentions {want!r}")
clean()

# ---- Sweeps and maps --------------------------------------------------------------

rc, out, err = sh("sweep M0 14000 20000 7; plot sweep to s.pdf; plot sweep to s.png size 800x600; "
                  "plot map to x.png")
eq(rc, 1, "plot map after a 1-D sweep: status")
eq(first_line(err), "-e:1: plot: the last sweep is one-dimensional (over M0): plot sweep draws it; "
   "plot map needs a sweep of two parameters", "plot map after a 1-D sweep: message")
eq(png_size(path("s.png")), (800, 600), "plot sweep: PNG size")
eq(pdf_pages(path("s.pdf")), 1, "plot sweep: one PDF page")
text = pdf_text(path("s.pdf"))
for want in ["M0 (Nm)", "(rad/s)", "equilibrium, stable", "equilibrium, unstable",
             "stability boundary", "M0 = 15138", "(1/s)"]:
    check(want in text, f"s.pdf: text {want!r} in {text!r}")
check("attractor" not in text, "no attractor without transients")
check(not os.path.exists(path("x.png")), "no file from the failed plot map")

rc, out, err = sh("sweep M0 14000 20000 4 transient 1 settle 0.5; plot sweep to t.pdf; "
                  "plot sweep to u.pdf series Mshaft; plot list")
eq((rc, err), (0, ""), "plot sweep of a sweep with transients: status")
text = pdf_text(path("t.pdf"))
for want in ["attractor, max", "attractor, min", "(t \u2265 0.5 s)", "equilibrium, unstable"]:
    check(want in text, f"t.pdf: text {want!r} in {text!r}")
check("(Nm)" in pdf_text(path("u.pdf")), "series Mshaft: the axis in Nm")
check("1. t.pdf [sweep]" in out and "Sweep of M0 from 14000 to 20000 Nm (4 points)" in out
      and "min/max of w1 on the attractor of a 1 s transient after t = 0.5 s" in out
      and "other parameters: Km = -10000 Nms/rad" in out, f"sweep caption: {out!r}")
rc, out, err = sh("sweep M0 14000 20000 3 transient 0.2; plot sweep to v.png series Mt1")
eq(first_line(err), "-e:1: plot: the sweep kept the attractor of w1, Mshaft only, not of Mt1 (the "
   "equilibrium of Mt1 alone would be drawn without it)", "series not kept by the sweep")
check(not os.path.exists(path("v.png")), "no file for a series the sweep did not keep")

rc, out, err = sh("sweep M0 14000 20000 5 Km -15000 -5000 3; plot map to m.svg; "
                  "plot map to m.pdf; plot map to n.pdf sigma; plot list; plot sweep to y.png")
eq(rc, 1, "plot sweep after a map: status")
eq(first_line(err), "-e:1: plot: the last sweep is a map over M0 and Km: plot map draws it",
   "plot sweep after a map: message")
root = svg_root(path("m.svg"))
check(root is not None and root.tag == SVG + "svg", "m.svg: an <svg> root")
text = pdf_text(path("m.pdf"))
for want in ["M0 (Nm)", "Km (Nms/rad)", "stable equilibrium", "unstable equilibrium"]:
    check(want in text, f"m.pdf: text {want!r} in {text!r}")
text = pdf_text(path("n.pdf"))
check("max Re" in text and "(1/s)" in text, f"n.pdf: the colour bar's label: {text!r}")
check("1. m.svg [map]" in out and "3. n.pdf [map]" in out
      and "Stability map over M0 = 14000..20000 Nm (5 points) and Km = -15000..-5000 Nms/rad "
          "(3 points)" in out, f"map captions: {out!r}")
check(not os.path.exists(path("y.png")), "no file from the failed plot sweep")
clean()

# The branch of cycles: stable and unstable parts, the special points in the legend.
rc, out, err = sh("set M0 17000; limitcycle; branch cycle M0 14500; plot branch to br.pdf; "
                  "plot branch to br.png")
eq((rc, err), (0, ""), "plot branch: status")
text = pdf_text(path("br.pdf"))
for want in ["cycle, stable", "cycle, unstable", "Neimark-Sacker", "largest free", "14919"]:
    check(want in text, f"br.pdf: {want!r} in {text!r}")
check(png_size(path("br.png")) == (1200, 800), "br.png: the default size")
rc, out, err = sh("plot branch to nb.png")
check(rc == 1 and "no branch of cycles or steady states yet: use branch cycle or branch steady first" in err,
      f"plot branch without one: {err!r}")
clean()

# Many series in one panel: distinct styles (a colour taken again gets the
# next dash pattern) and a y label that fits (the legend names them).
rc, out, err = sh("run 0.3; plot time w1 s1 tau1 Mt1 to many.svg; plot time w1 s1 tau1 Mt1 to many.pdf")
eq((rc, err), (0, ""), "four series of wheel 1 in one panel")
data = open(path("many.svg")).read()
# cairo 1.16 writes style="stroke-dasharray:..."; 1.18 an attribute stroke-dasharray="..."
dashes = set(re.findall(r'stroke-dasharray(?::|=")([^;"]*)', data)) - {"none"}
check(len(dashes) >= 3, f"many.svg: at least 3 dash patterns besides solid: {dashes}")
text = pdf_text(path("many.pdf")).replace("\xa0", " ")
check("4 series (units in the legend)" in text, f"many.pdf: a short y label: {text!r}")
check("s1 (m/s)" in text.replace("s 1", "s1") or "(m/s)" in text, f"many.pdf: units in the legend: {text!r}")
clean()

# A sweep without a transient (issue 25 item 3): the equilibrium's Mshaft,
# no attractor drawn nor in the legend, and the command says why.
rc, out, err = sh("sweep M0 14000 17000 3; plot sweep to sw.pdf series Mshaft")
eq((rc, err), (0, ""), "plot sweep series Mshaft without a transient: status")
text = pdf_text(path("sw.pdf"))
check("attractor" not in text and "equilibrium, stable" in text, f"sw.pdf legend: {text!r}")
check("no attractor is drawn: the sweep ran no transient" in out, f"the command says why: {out!r}")
clean()

# plot multipliers (issue 26): the Floquet figure of the last cycle, or of the
# last branch when that came later; the legend names what is marked.
rc, out, err = sh("plot multipliers to nm.pdf")
check(rc == 1 and "no cycle yet: use limitcycle" in err and not os.path.exists(path("nm.pdf")),
      f"plot multipliers without a cycle: {err!r}")
rc, out, err = sh("run 3; limitcycle; plot multipliers to mu.pdf; plot list")
eq((rc, err), (0, ""), "plot multipliers of the cycle: status")
text = pdf_text(path("mu.pdf")).replace("\xa0", " ")
for part in ("unit circle", "locked: 2", "trivial 1", "free, |", "Re", "Im"):
    check(part in text, f"mu.pdf names {part!r}: {text!r}")
check("Floquet multipliers of the periodic orbit M0=15300" in out and "2 locked" in out,
      f"plot list gives its caption: {out!r}")
rc, out, err = sh("run 3; limitcycle; branch cycle M0 15280 points 4; plot multipliers to mb.pdf")
eq((rc, err), (0, ""), "plot multipliers of the branch: status")
text = pdf_text(path("mb.pdf")).replace("\xa0", " ")
check("along the branch" in text and "of a stable cycle" in text, f"mb.pdf: {text!r}")
clean()

shutil.rmtree(WORK, ignore_errors=True)
done("test_plot")
