"""A figure in a real terminal: Debian's xterm as a VT340 (`xterm -ti vt340`,
sixel graphics) under Xvfb, the prompt typed into it (TIOCSTI on its
terminal), `plot time` shown by the detection of `set display auto` (xterm
answers the device attributes with 4, sixel), then a screenshot of the
screen (xwd) in which the figure is found and compared with `plot save`'s PNG
of the same figure.

Needs the Debian packages xvfb, xterm and x11-apps (xwd); skips (exit 77)
with a message where they are missing or Xvfb or xterm cannot start.  Run it
alone: meson test -C build cli_xterm --verbose."""
import fcntl
import os
import shutil
import subprocess
import sys
import tempfile
import time

import termdecode
import pngimg
from sslib import EXE, check, done


def skip(why):
    print(f"SKIP: {why}")
    sys.exit(77)


for prog in ("Xvfb", "xterm", "xwd"):
    if not shutil.which(prog):
        skip(f"{prog} is not installed (Debian: apt-get install xvfb xterm x11-apps)")

d = tempfile.mkdtemp()
# a free display number
disp = next((n for n in range(90, 140) if not os.path.exists(f"/tmp/.X11-unix/X{n}")
             and not os.path.exists(f"/tmp/.X{n}-lock")), None)
if disp is None:
    skip("no free X display number from :90 to :139")
xvfb = subprocess.Popen(["Xvfb", f":{disp}", "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                        stdout=subprocess.DEVNULL, stderr=open(os.path.join(d, "xvfb.log"), "w"))
procs = [xvfb]


def cleanup():
    for p in reversed(procs):
        if p.poll() is None:
            p.terminate()
            try:
                p.wait(5)
            except subprocess.TimeoutExpired:
                p.kill()


env = dict(os.environ, DISPLAY=f":{disp}", XDG_STATE_HOME=tempfile.mkdtemp(), INPUTRC="/dev/null")
for k in ("KITTY_WINDOW_ID", "TERM_PROGRAM", "LC_TERMINAL", "TMUX", "TERM"):
    env.pop(k, None)
end = time.time() + 10
while time.time() < end and not os.path.exists(f"/tmp/.X11-unix/X{disp}") and xvfb.poll() is None:
    time.sleep(0.1)
if xvfb.poll() is not None or not os.path.exists(f"/tmp/.X11-unix/X{disp}"):
    cleanup()
    skip("Xvfb did not start: " + open(os.path.join(d, "xvfb.log")).read()[-300:])

# The prompt's input, typed into xterm's terminal by a process on it.
typist = os.path.join(d, "type.py")
lines = ["run 1", "plot time w1 w2 | twist", "plot save shown.png"]
with open(typist, "w") as f:
    f.write(f"""import fcntl, os, sys, termios, time
time.sleep(1.0)
fd = os.open("/dev/tty", os.O_RDWR)
try:
    for line in {lines!r}:
        for ch in (line + "\\r").encode():
            fcntl.ioctl(fd, termios.TIOCSTI, bytes([ch]))
        for _ in range(25 if not line.startswith("plot save") else 300):
            time.sleep(0.1)
            if os.path.exists("shown.png"):
                break
    open("typed", "w").close()
except OSError as e:
    open("typed", "w").write(str(e))
""")
# the colours of the screen: a dark background and green text, so that the
# figure (white around its axes) stands out
xterm = subprocess.Popen(
    ["xterm", "-ti", "vt340", "-geometry", "110x70+0+0", "-b", "0", "-bw", "0",
     "-bg", "#203040", "-fg", "#80ff80",
     "-e", "sh", "-c", f"{sys.executable} {typist} & exec {EXE}"],
    cwd=d, env=env, stdout=subprocess.DEVNULL, stderr=open(os.path.join(d, "xterm.log"), "w"))
procs.append(xterm)
end = time.time() + 60
while time.time() < end and not os.path.exists(os.path.join(d, "typed")) and xterm.poll() is None:
    time.sleep(0.2)
if xterm.poll() is not None and not os.path.exists(os.path.join(d, "typed")):
    cleanup()
    skip("xterm did not start: " + open(os.path.join(d, "xterm.log")).read()[-300:])
why = open(os.path.join(d, "typed")).read() if os.path.exists(os.path.join(d, "typed")) else ""
if why:
    cleanup()
    skip(f"cannot type into xterm's terminal (TIOCSTI): {why}")
check(os.path.exists(os.path.join(d, "shown.png")), "plot save wrote the figure shown")
time.sleep(1.0)
shot = os.path.join(d, "screen.xwd")
with open(shot, "wb") as f:
    rc = subprocess.run(["xwd", "-root", "-silent"], stdout=f, env=env).returncode
cleanup()
check(rc == 0, "xwd took the screenshot")
if rc != 0 or not os.path.exists(os.path.join(d, "shown.png")):
    done("xterm")

screen = termdecode.xwd(shot)
ref = pngimg.read(os.path.join(d, "shown.png"))
# sized to the terminal (TIOCGWINSZ's pixels: xterm answers no XTWINOPS by
# default): 110 columns of its default font less one, 3:2 (70 rows are room)
check(110 * 5 <= ref[0] <= 110 * 12 and ref[1] == round(ref[0] * 2 / 3),
      f"the figure sized to the terminal (its width less a cell, 3:2): {ref[:2]}")
# The figure on the screen: the box of its white (xterm's own colours are
# dark blue and green).
w, h, rows = screen
xs, ys = [], []
for y in range(h):
    r = rows[y]
    for x in range(0, w, 1):
        if r[3 * x] > 250 and r[3 * x + 1] > 250 and r[3 * x + 2] > 250:
            xs.append(x)
            ys.append(y)
if not xs:
    check(False, "no figure on the screen (no white pixel)")
    done("xterm")
x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
print(f"the figure on the screen: {x1 - x0 + 1} x {y1 - y0 + 1} px at ({x0}, {y0})")
got = pngimg.crop(screen, x0, y0, ref[0], ref[1])
pngimg.write(os.path.join(d, "found.png"), got)
mean, far = termdecode.compare(got, ref)
print(f"screen against the PNG: mean difference {mean:.2f} a channel, "
      f"{100 * far:.2f}% of the pixels off by more than 24")
check((x1 - x0 + 1, y1 - y0 + 1) == ref[:2], f"the white box is the figure's size: "
      f"{x1 - x0 + 1} x {y1 - y0 + 1}")
check(mean < 3.0 and far < 0.02, f"the screen shows the figure: mean {mean:.2f}, "
      f"{100 * far:.2f}% far")
if os.environ.get("SS_KEEP_SCREENSHOT"):
    shutil.copy(os.path.join(d, "found.png"), os.environ["SS_KEEP_SCREENSHOT"])
done("xterm")
