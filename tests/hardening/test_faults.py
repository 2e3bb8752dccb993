"""Issue 7: faults and limits.  The integrator failing, files that cannot be
written (a full disk, a missing or read-only directory, a directory, a
file-size limit hit half-way), a script deleted or truncated while it is
read, and the size limits: each gives a clear error, leaves no partial file,
and the session goes on.  share/FAULTS.md lists the same cases."""
import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "cli"))
from sslib import EXE, check, done, ev, run  # noqa: E402


def no_temporaries(d, what):
    left = [f for f in os.listdir(d) if f.startswith(".")]
    check(not left, f"{what}: temporary files left: {left}")


work = tempfile.mkdtemp()

# --- the integrator failing: the error has the time and the cause, the
# session goes on (with -k the next command runs and sees the old state).
rc, out, err = ev("set Km 1e6; run 10; show Km; set Km -10000; run 0.2; stats", "-k")
check(rc == 1, f"run-away drive: exit status {rc}")
check("method failed at t = " in err and "the drive runs away" in err,
      f"run-away drive message: {err!r}")
check("Km = 1e+06 Nms/rad" in out, f"Km still shown after the failure: {out!r}")
check(re.search(r"partial\s+no", out) is not None, f"a later run works: {out!r}")
rc, out, err = ev("set maxsteps 50; run 1")
check(rc == 1 and "maxsteps = 50 steps and reached only t = " in err, f"step limit: {err!r}")
rc, out, err = ev("set rtol 1e-14 atol 1e-16; run 0.05")
check(rc == 0, f"the tightest tolerances the table accepts still run: {err!r}")
rc, out, err = ev("set rtol 1e-15")
check(rc == 1 and "rtol = 1e-15 is out of range: accepted [1e-14, 0.01]" in err, f"rtol range: {err!r}")
rc, out, err = ev("set chat_n 3 chat_window 10; run 1")
check(rc == 1 and "chattering: wheel " in err and "(limits: chat_n, chat_window)" in err,
      f"chattering guard: {err!r}")

# --- files that cannot be written.
os.symlink("/dev/full", os.path.join(work, "full.csv"))
rc, out, err = ev("run 0.2; export full.csv", cwd=work)
check(rc == 1 and "cannot write 'full.csv': No space left on device" in err, f"/dev/full: {err!r}")
check(os.path.islink(os.path.join(work, "full.csv")), "the link to /dev/full is kept")
rc, out, err = ev("run 0.2; export nodir/x.csv", cwd=work)
check(rc == 1 and "cannot write 'nodir/x.csv': No such file or directory" in err, f"missing dir: {err!r}")
rc, out, err = ev("run 0.2; export /proc/stickslip.csv", cwd=work)
check(rc == 1 and "cannot write '/proc/stickslip.csv'" in err, f"read-only directory: {err!r}")
os.mkdir(os.path.join(work, "adir.csv"))
rc, out, err = ev("run 0.2; export adir.csv", cwd=work)
check(rc == 1 and "it is a directory" in err, f"directory: {err!r}")
os.mkdir(os.path.join(work, "rdir.md"))
rc, out, err = ev("report rdir", cwd=work)
check(rc == 1 and "cannot write 'rdir.md': it is a directory" in err, f"report onto a directory: {err!r}")
check(not os.path.exists(os.path.join(work, "rdir.html")), "report: no HTML without its Markdown")
no_temporaries(work, "after the failed writes")

# A file-size limit hit half-way: the old file is untouched, no temporary left.
old = os.path.join(work, "keep.csv")
with open(old, "w") as f:
    f.write("old content\n")


def limit_fsize():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))


p = subprocess.run([EXE, "-q", "-e", "run 2; export keep.csv"], cwd=work, capture_output=True,
                   preexec_fn=limit_fsize, env=dict(os.environ, XDG_STATE_HOME=work))
err = p.stderr.decode()
check(p.returncode == 1 and "cannot write 'keep.csv': File too large" in err, f"file-size limit: {err!r}")
check(open(old).read() == "old content\n", "the old file survived the failed export")
no_temporaries(work, "after the file-size limit")

# --- a script deleted or truncated while it is read.
script = os.path.join(work, "long.ss")


def write_script():
    with open(script, "w") as f:
        f.write("run 5\n" + "show M0\n" * 3000)


def wait_until_read(pid, path, timeout=30):
    """Waits until process pid has the file open and has read from it (its
    file position is past 0), so that what is done to the file next happens
    while the script is running, however slow the build."""
    end = time.time() + timeout
    while time.time() < end:
        try:
            for fd in os.listdir(f"/proc/{pid}/fd"):
                try:
                    if os.readlink(f"/proc/{pid}/fd/{fd}") == path:
                        with open(f"/proc/{pid}/fdinfo/{fd}") as f:
                            if int(f.readline().split()[1]) > 0:
                                return True
                except OSError:
                    pass
        except OSError:
            pass
        time.sleep(0.002)
    return False


write_script()
p = subprocess.Popen([EXE, "-q", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=work)
check(wait_until_read(p.pid, script), "the program opened and read the script")
os.unlink(script)
out, err = p.communicate(timeout=60)
check(p.returncode == 0 and out.decode().count("M0") == 3000,
      f"a deleted script is read to its end from the open file: {p.returncode} {err!r}")
write_script()
p = subprocess.Popen([EXE, "-q", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=work)
check(wait_until_read(p.pid, script), "the program opened and read the script")
open(script, "w").close()
out, err = p.communicate(timeout=60)
err = err.decode()
check(p.returncode == 1 and "the script was truncated while being read (" in err,
      f"a truncated script fails cleanly: {p.returncode} {err!r}")

# --- limits: asking for more gets the limit and the setting that raises it.
rc, out, err = ev("set dt 1e-6; run 100")
check(rc == 1 and "the limit is maxpoints = 2000000 (raise it with set maxpoints" in err,
      f"output points: {err!r}")
rc, out, err = ev("set maxpoints 1e8")
check(rc == 1 and "maxpoints = 1e+08 is out of range" in err, f"maxpoints cap: {err!r}")
rc, out, err = ev("sweep M0 1 2 2000 Km -1 -2 1000")
check(rc == 1 and "2000 x 1000 points: at most 1000000 in one sweep; split the grid with shard K/N" in err,
      f"sweep points: {err!r}")
rc, out, err = ev("run 0.1; plot time " + "w1 " * 17 + "to x.png", cwd=work)
check(rc == 1 and "at most 16 series" in err, f"series per plot: {err!r}")
rc, out, err = ev("run 0.1; plot time w1" + " | w1" * 8 + " to x.png", cwd=work)
check(rc == 1 and "at most 8 panels" in err, f"panels per plot: {err!r}")
rc, out, err = ev("set M0 " + "9" * 5000)
check(rc == 1 and "-e:1: line too long (5007 bytes; the limit is 4096): refused" in err,
      f"overlong line: {err!r}")

# --- signals: output piped into head ends quietly.
p = subprocess.run(f"'{EXE}' -q -e 'run 1; events' | head -1", shell=True, capture_output=True)
check(p.stderr == b"", f"SIGPIPE into head: stderr {p.stderr!r}")

done("faults")
