"""Figures in the terminal (issue 26): plot without `to FILE` at the prompt on
a pseudo-terminal, the kitty, iTerm2 and sixel streams decoded back here
(tests/cli/termdecode.py) and compared with `plot save`'s PNG of the same
figure; the protocol found by asking the terminal (the test answers as a
terminal would, or not at all); nothing but text down a pipe or into a file;
the pager for long output."""
import fcntl
import os
import pty
import re
import select
import struct
import subprocess
import tempfile
import termios
import time

import pngimg
import termdecode
from sslib import EXE, check, done, ev, run

PROMPT = b"stickslip> "
IMAGE_ESC = (b"\x1bP", b"\x1b_G", b"\x1b]1337", b"\x1b[c", b"\x1b[14t", b"\x1b[16t")


class Term:
    """stickslip at its prompt on a pseudo-terminal of rows x cols cells and
    xpix x ypix pixels; answer(queries) returns the terminal's answers."""

    def __init__(self, cwd, rows=30, cols=100, xpix=800, ypix=480, env=None, answer=None):
        e = dict(os.environ, XDG_STATE_HOME=tempfile.mkdtemp(), TERM="xterm-256color",
                 INPUTRC="/dev/null", SS_TERM_TIMEOUT_MS="300")
        for k in ("KITTY_WINDOW_ID", "TERM_PROGRAM", "LC_TERMINAL", "TMUX", "PAGER"):
            e.pop(k, None)
        e.update(env or {})
        self.answer = answer
        self.pid, self.fd = pty.fork()
        if self.pid == 0:
            os.chdir(cwd)
            fcntl.ioctl(0, termios.TIOCSWINSZ, struct.pack("HHHH", rows, cols, xpix, ypix))
            os.execve(EXE, [EXE], e)
        self.buf = b""
        self.until(PROMPT, 10)

    def until(self, pat, timeout):
        """Reads until pat is in the output since the last mark."""
        end = time.time() + timeout
        while time.time() < end and pat not in self.buf:
            r, _, _ = select.select([self.fd], [], [], 0.05)
            if not r:
                continue
            try:
                data = os.read(self.fd, 1 << 20)
            except OSError:
                break
            if not data:
                break
            self.buf += data
            if self.answer and b"\x1b[c" in data:
                os.write(self.fd, self.answer(data))
        return pat in self.buf

    def do(self, line, timeout=30):
        """Types line; returns the bytes it printed, up to the next prompt."""
        self.buf = b""
        os.write(self.fd, line.encode() + b"\r")
        self.until(b"\n", timeout)
        start = self.buf.index(b"\n") + 1 if b"\n" in self.buf else 0
        end = time.time() + timeout
        while time.time() < end and not self.buf.endswith(PROMPT):
            self.until(b"\x00", 0.05)
        return self.buf[start:-len(PROMPT)] if self.buf.endswith(PROMPT) else self.buf[start:]

    def quit(self):
        os.write(self.fd, b"quit\r")
        end = time.time() + 10
        while time.time() < end:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                return os.waitstatus_to_exitcode(status)
            self.until(b"\x00", 0.05)
        os.kill(self.pid, 9)
        return -9


d = tempfile.mkdtemp()

# ---- Forced protocols: each stream decoded is the figure plot save writes -----------
t = Term(d)
t.do("run 1")
for mode in ("kitty", "iterm", "sixel"):
    t.do(f"set display {mode}")
    out = t.do("plot time w1 w2 | twist")
    saved = t.do(f"plot save {mode}.png")
    m = re.search(rb"wrote \S+ \((\d+) x (\d+) px\)", saved)
    check(m is not None, f"{mode}: plot save says what it wrote: {saved!r}")
    size = (int(m.group(1)), int(m.group(2))) if m else (0, 0)
    # 800 x 480 px in 100 x 30 cells: 8 x 16 a cell; the width less a cell,
    # 3:2 but no higher than 27 rows
    check(size == (792, 432), f"{mode}: the figure sized to the terminal: {size}")
    png = open(os.path.join(d, f"{mode}.png"), "rb").read()
    if mode == "kitty":
        got = termdecode.kitty(out)
        check(got is not None, f"kitty: an image in {out[:80]!r}")
        if got:
            keys, data = got
            check(keys.get(b"a") == b"T" and keys.get(b"f") == b"100", f"kitty keys {keys}")
            check(data == png, f"kitty carries the PNG plot save wrote ({len(data)} and "
                               f"{len(png)} bytes)")
    elif mode == "iterm":
        got = termdecode.iterm(out)
        check(got is not None, f"iterm: an image in {out[:80]!r}")
        if got:
            args, data = got
            check(args.get(b"inline") == b"1" and args.get(b"width") == b"792px",
                  f"iterm arguments {args}")
            check(data == png, "iterm carries the PNG plot save wrote")
    else:
        img = termdecode.sixel(out)
        check(img is not None, f"sixel: an image in {out[:80]!r}")
        if img:
            ref = pngimg.read(os.path.join(d, "sixel.png"))
            check(img[:2] == ref[:2], f"sixel size {img[:2]} = the PNG's {ref[:2]}")
            if img[:2] == ref[:2]:
                mean, far = termdecode.compare(img, ref)
                print(f"sixel against the PNG: mean difference {mean:.2f} a channel, "
                      f"{100 * far:.2f}% of the pixels off by more than 24")
                check(mean < 2.0 and far < 0.01,
                      f"sixel pixels as the PNG's: mean {mean:.2f}, {100 * far:.2f}% far")
    check(b"not shown" not in out, f"{mode}: no note when shown")
# size and the saved SVG: the same figure as a page
out = t.do("plot characteristic size 400x300")
check(termdecode.sixel(out)[:2] == (400, 300), "size WxH sizes the terminal figure")
saved = t.do("plot save c.svg").decode()
check("wrote c.svg" in saved and "400 x 300 px" in saved, f"plot save c.svg: {saved!r}")
svg = open(os.path.join(d, "c.svg")).read()
check("<svg" in svg, "c.svg is an SVG")
# set display none: the note only
t.do("set display none")
out = t.do("plot time w1")
check(not any(s in out for s in IMAGE_ESC) and b"not shown: set display none" in out,
      f"display none: a note only: {out!r}")
out = t.do("plot time w1 to e.png display")
check(b"wrote e.png" in out and b"(written, not shown: set display none)" in out and
      b"plot save" not in out, f"to FILE display where none is shown: written, not shown: {out!r}")
# a written file shown too (display) and not otherwise
t.do("set display sixel")
out = t.do("plot time w1 to f.png display")
check(b"wrote f.png" in out and termdecode.sixel(out) is not None, "to FILE display: shown too")
out = t.do("plot time w1 to g.png")
check(b"\x1bP" not in out, "to FILE alone: not shown")
out = t.do("set display blue")
check(b"accepted auto, kitty, iterm, sixel or none" in out, f"a bad display: {out!r}")
check(t.quit() == 0, "quit")

# ---- Asking the terminal ------------------------------------------------------------
DA1_SIXEL = b"\x1b[?62;4;22c"
DA1_PLAIN = b"\x1b[?62;22c"


def asked(answer, env=None, **kw):
    """The bytes of `plot time w1` in a new session whose terminal answers so,
    and whether the prompt works after it."""
    t = Term(d, answer=answer, env=env, **kw)
    t.do("run 0.2")
    out = t.do("plot time w1")
    echo = t.do("echo still here")
    t.quit()
    return out, b"still here" in echo


out, ok = asked(lambda q: DA1_SIXEL)
check(termdecode.sixel(out) is not None and ok, f"DA1 with 4: sixel, the prompt back: {out[:200]!r}")
# no pixels in the window size: a cell's (XTWINOPS 16t) times the cells; the
# largest sixel image (XTSMGRAPHICS) bounds it
out, ok = asked(lambda q: b"\x1b[4;480;800t\x1b[6;16;8t\x1b[?1;0;256S\x1b[?2;0;640;400S" +
                DA1_SIXEL, xpix=0, ypix=0)
img = termdecode.sixel(out)
check(img is not None and img[:2] == (640, 400) and ok,
      f"sized by the terminal's answers: {img[:2] if img else out[:200]!r}")
out, ok = asked(lambda q: b"\x1b_Gi=31;OK\x1b\\" + DA1_PLAIN)
check(termdecode.kitty(out) is not None and ok, f"kitty's OK: kitty: {out[:200]!r}")
out, ok = asked(lambda q: DA1_PLAIN)
check(b"figure not shown: the terminal (TERM=xterm-256color) shows no images" in out and ok and
      b"\x1bP" not in out and b"\x1b]1337" not in out and termdecode.kitty(out) is None,
      f"no image protocol: the queries, then the note only: {out!r}")
out, ok = asked(None)
check(b"did not answer" in out and ok, f"no answer: the note after the time-out: {out!r}")
out, ok = asked(None, env={"TERM_PROGRAM": "iTerm.app"})
check(termdecode.iterm(out) is not None and ok, "TERM_PROGRAM=iTerm.app: iTerm2's images")
out, ok = asked(None, env={"TERM": "dumb"})
check(b"TERM is dumb" in out and ok, f"TERM=dumb: not asked: {out!r}")
# Ctrl-C while the terminal is asked (it never answers): back at the prompt
t = Term(d, env={"SS_TERM_TIMEOUT_MS": "5000"})
t.do("run 0.2")
t.buf = b""
os.write(t.fd, b"plot time w1\r")
time.sleep(0.5)
os.write(t.fd, b"\x03")
t.until(PROMPT, 3)
t0 = time.time()
echo = t.do("echo back")
check(b"back" in echo and time.time() - t0 < 2, f"Ctrl-C ends the query: {echo!r}")
t.quit()

# ---- Never escapes into a pipe or a file ------------------------------------------
rc, o, e = run("-e", "run 0.2; set display sixel; plot time w1; plot time w1 to p.png display; "
               "plot save q.png", cwd=d)
check(rc == 0 and "\x1b" not in o + e, f"-e to a pipe: no escape at all: {o!r} {e!r}")
check("(figure not shown: the output is not a terminal; plot save FILE writes it)" in o,
      f"the note: {o!r}")
rc, o, e = ev("plot save a.png", cwd=d)
check(rc == 1 and "plot: no figure yet: draw one first (e.g. plot time w1)" in e,
      f"plot save before any figure: {e!r}")
rc, o, e = ev("run 0.2; plot time w1", cwd=d)
check(rc == 0 and o == "" and e == "", f"-q: not even the note: {o!r} {e!r}")
check(open(os.path.join(d, "p.png"), "rb").read() == open(os.path.join(d, "q.png"), "rb").read(),
      "plot save writes the figure as plot ... to FILE would")
# the prompt with its output a pipe (stdin the terminal)
m, s = os.openpty()
fcntl.ioctl(s, termios.TIOCSWINSZ, struct.pack("HHHH", 30, 100, 800, 480))
env = dict(os.environ, XDG_STATE_HOME=tempfile.mkdtemp(), TERM="xterm", INPUTRC="/dev/null",
           KITTY_WINDOW_ID="1")
p = subprocess.Popen([EXE], stdin=s, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=d,
                     env=env)
os.close(s)
os.write(m, b"run 0.2\rset display kitty\rplot time w1\rhelp\rquit\r")
o, e = p.communicate(timeout=60)
os.close(m)
check(not any(x in o + e for x in IMAGE_ESC) and b"output is not a terminal" in o,
      f"the prompt's output to a pipe: no image, no query: {o[-300:]!r}")
check(b"Session:" in o, "help into a pipe: not paged")

# ---- The pager -----------------------------------------------------------------
paged = os.path.join(d, "paged.txt")
envp = {"PAGER": f"echo \"$LESS\" > {paged}.less; cat > {paged}"}
t = Term(d, rows=20, env=envp)
out = t.do("help")
text = open(paged).read() if os.path.exists(paged) else ""
check("Session:" in text and b"Session:" not in out, f"help (long) through $PAGER: {out[:100]!r}")
check(open(paged + ".less").read().strip() == "FRX", "LESS=FRX for the pager, as git does")
os.remove(paged)
out = t.do("show M0")
check(b"M0 = 15300 Nm" in out and not os.path.exists(paged), "short output: not paged")
t.do("set pager off")
out = t.do("help")
check(b"Session:" in out and not os.path.exists(paged), "set pager off: printed")
t.quit()
# PAGER unset and no less on PATH: printed, without a complaint
t = Term(d, rows=20, env={"PATH": tempfile.mkdtemp()})
out = t.do("help")
check(b"Session:" in out and b"pager" not in out.split(b"Session:")[0],
      f"no PAGER, no less: printed: {out[:120]!r}")
t.quit()
done("termimg")
