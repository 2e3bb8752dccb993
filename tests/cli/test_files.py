"""Files as the shell's `>` writes them (issue 25 items 7, 8, 16, 17): every
writer (export, save, plot, report, an analysis's `to FILE`, merge) refuses,
as an ordinary user, a file that user may not write ("Permission denied",
naming it, the file untouched), keeps the mode of a file it replaces (600
stays 600) and its hard links; root writes a 444 file as `>` does; merge
refuses an output that is one of its shards (also through a link); "-" is
standard output for export, save, `to -` and plot, with nothing else there;
grid times read as written (dt 0.3: 0.9) and a 2-point run plots."""
import os
import shutil
import subprocess
import tempfile

from sslib import EXE, ev, eq, check, done

ROOT = os.geteuid() == 0
# As root the unprivileged part runs as nobody, in a directory of its own
# under /tmp (the test's scratch directory is not nobody's to enter).
AS_USER = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"] if ROOT else []
BASE = tempfile.mkdtemp(prefix="ss-files-", dir="/tmp")
os.chmod(BASE, 0o755)
U = os.path.join(BASE, "u")
os.mkdir(U)
user_ok = True
if ROOT:
    os.chown(U, 65534, 65534)
    if not shutil.which("setpriv") or subprocess.run(AS_USER + ["true"]).returncode != 0:
        user_ok = False
        print("test_files: SKIPPED the unprivileged part: setpriv cannot become nobody here")


def p(name):
    return os.path.join(U, name)


def runu(cmds, quiet=True):
    """stickslip -e CMDS as the ordinary user, in its directory."""
    env = dict(os.environ, XDG_STATE_HOME=U, TMPDIR=U)
    r = subprocess.run(AS_USER + [EXE] + (["-q"] if quiet else []) + ["-e", cmds], cwd=U, env=env,
                       capture_output=True, timeout=120)
    return r.returncode, r.stdout, r.stderr.decode("utf-8", "replace")


def put(name, text, mode):
    with open(p(name), "w") as f:
        f.write(text)
    if ROOT:
        os.chown(p(name), 65534, 65534)
    os.chmod(p(name), mode)


def read(name):
    with open(p(name), "rb") as f:
        return f.read()


def mode(name):
    return os.stat(p(name)).st_mode & 0o7777


if user_ok:
    # shards for merge, computed as the user
    rc, o, err = runu("sweep M0 15000 16000 2 shard 1/2 to s1.json; "
                      "sweep M0 15000 16000 2 shard 2/2 to s2.json")
    eq((rc, err), (0, ""), "the user's shards")
    writers = [("export", "run 0.05; export ro.csv t w1", "ro.csv"),
               ("save", "set M0 15000; save ro.ss", "ro.ss"),
               ("plot", "run 0.05; plot time w1 to ro.png", "ro.png"),
               ("plot svg", "run 0.05; plot time w1 to ro.svg", "ro.svg"),
               # Polach's law: a report without stick-slip, 0.2 s instead of 2.6 s; it is written as any
               ("report", "set friction polach; report ro", "ro.md"),
               ("characteristic to", "characteristic to ro.json", "ro.json"),
               ("equilibria to", "equilibria to eq.csv", "eq.csv"),
               ("merge to", "merge s1.json s2.json to m.csv", "m.csv")]
    # A file the user may not write (444): refused by name, untouched.
    for what, cmds, f in writers:
        put(f, "keep\n", 0o444)
        rc, o, err = runu(cmds)
        check(rc == 1 and "Permission denied" in err and f in err,
              f"{what}: a 444 file refused by name: status {rc}, {err!r}")
        eq((read(f), mode(f)), (b"keep\n", 0o444), f"{what}: the refused file is untouched")
        os.chmod(p(f), 0o644)
    # A mode-600 file stays 600 (it is never made world-readable).
    for what, cmds, f in writers:
        put(f, "old\n", 0o600)
        rc, o, err = runu(cmds)
        eq((rc, err), (0, ""), f"{what}: over a mode-600 file: status")
        check(read(f) != b"old\n", f"{what}: the 600 file was replaced")
        eq(oct(mode(f)), oct(0o600), f"{what}: the replaced file keeps mode 600")
    # Hard links are kept: the other name shows the new content.
    for what, cmds, f in writers:
        put(f, "old\n", 0o640)
        os.link(p(f), p("other-name"))
        rc, o, err = runu(cmds)
        eq((rc, err), (0, ""), f"{what}: over a file with two names: status")
        st, so = os.stat(p(f)), os.stat(p("other-name"))
        check(st.st_ino == so.st_ino and st.st_nlink == 2 and read(f) != b"old\n",
              f"{what}: the hard link is kept (inodes {st.st_ino}, {so.st_ino}, {st.st_nlink} links)")
        eq(read("other-name"), read(f), f"{what}: the other name shows the new content")
        eq(oct(mode(f)), oct(0o640), f"{what}: mode kept in place")
        os.unlink(p("other-name"))
    # A directory the user may not write: no temporary there, and `>` refuses
    # a new file in it; an existing writable file is written (in place).
    if ROOT:
        d = os.path.join(BASE, "rootdir")
        os.mkdir(d, 0o755)
        with open(os.path.join(d, "w.csv"), "w") as f:
            f.write("old\n")
        os.chmod(os.path.join(d, "w.csv"), 0o666)
        rc, o, err = runu(f"run 0.05; export {d}/w.csv t w1; export {d}/new.csv t w1")
        check(rc == 1 and f"cannot write '{d}/new.csv': Permission denied" in err,
              f"a new file in root's directory: {err!r}")
        with open(os.path.join(d, "w.csv")) as f:
            check(f.read().startswith("t [s],w1 [rad/s]\n"), "root's writable file written in place")
        st = os.stat(os.path.join(d, "w.csv"))
        eq((st.st_uid, oct(st.st_mode & 0o7777)), (0, oct(0o666)), "its owner and mode kept")
        eq(sorted(os.listdir(d)), ["w.csv"], "nothing left in the directory")

# Root writes a 444 file, as the shell's > does, and the mode stays 444.
if ROOT:
    f = os.path.join(BASE, "root444.csv")
    with open(f, "w") as fh:
        fh.write("keep\n")
    os.chmod(f, 0o444)
    sh = subprocess.run(["sh", "-c", f"echo x > {f}"]).returncode
    rc, o, err = ev(f"run 0.05; export {f} t w1")
    eq((rc, sh), (0, 0), f"root writes a 444 file as > does: {err!r}")
    eq(oct(os.stat(f).st_mode & 0o7777), oct(0o444), "root's 444 file keeps its mode")

# merge refuses an output that is one of its shards (same file, hard or
# symbolic link), by name; the shard is kept.
W = tempfile.mkdtemp()
rc, o, err = ev(f"sweep M0 15000 16000 2 shard 1/2 to {W}/s1.json; "
                f"sweep M0 15000 16000 2 shard 2/2 to {W}/s2.json; merge {W}/s1.json {W}/s2.json to {W}/all.csv")
eq((rc, err), (0, ""), "shards and their merge")
os.symlink("s1.json", f"{W}/sym.json")
os.link(f"{W}/s1.json", f"{W}/hard.json")
with open(f"{W}/s1.json", "rb") as fh:
    shard = fh.read()
for out, note in (("s1.json", ""), ("sym.json", " (the same file)"), ("hard.json", " (the same file)")):
    rc, o, err = ev(f"merge {W}/s1.json {W}/s2.json to {W}/{out}")
    check(rc == 1 and f"to '{W}/{out}' is the shard '{W}/s1.json'{note}: merging would overwrite "
          "its own input" in err, f"merge to {out}: refused by name: {err!r}")
    with open(f"{W}/s1.json", "rb") as fh:
        eq(fh.read(), shard, f"merge to {out}: the shard is kept")
rc, o, err = ev(f"merge {W}/s*.json to {W}/s2.json")
check(rc == 1 and "is the shard" in err, f"merge by pattern onto a shard: {err!r}")

# "-" is standard output: only the data there, no "wrote" line.
rc, o, err = ev(f"set dt 0.3; run 1; export {W}/d.csv t w1")
eq((rc, err), (0, ""), "export to a file")
with open(f"{W}/d.csv") as fh:
    csv = fh.read()
eq([l.split(",")[0] for l in csv.splitlines()], ["t [s]", "0", "0.3", "0.6", "0.9", "1"],
   "grid times as the user writes them (dt 0.3: 0.9, not 0.8999999999999999)")
for q in ([], ["-q"]):
    r = subprocess.run([EXE, *q, "-e", "set dt 0.3; run 1; export - t w1"] if q else
                       [EXE, "-e", "set dt 0.3; run 1 ; export - t w1"], capture_output=True)
    out = r.stdout.decode()
    eq(out[out.index("t [s]"):], csv, f"export - {q}: the CSV on standard output")
    check("wrote" not in out + r.stderr.decode(), f"export -: no 'wrote' line: {out!r}")
rc, o, err = ev(f"equilibria to {W}/e.csv; characteristic to {W}/c.json")
r = subprocess.run([EXE, "-e", "equilibria to -"], capture_output=True)
with open(f"{W}/e.csv") as fh:
    eq(r.stdout.decode(), fh.read(), "equilibria to -: only the CSV on standard output")
check("Steady rolling states" in r.stderr.decode() and "wrote" not in r.stderr.decode(),
      f"equilibria to -: its table on standard error, no 'wrote': {r.stderr.decode()!r}")
rc, o, err = ev("characteristic to -.json")
with open(f"{W}/c.json") as fh:
    eq(o, fh.read(), "characteristic to -.json: the JSON on standard output")
rc, o, err = ev(f"merge {W}/s1.json {W}/s2.json to -")
with open(f"{W}/all.csv") as fh:
    eq((rc, o), (0, fh.read()), "merge ... to -: the merged CSV on standard output")
rc, o, err = ev(f"set M0 15000; save {W}/x.ss")
rc, o, err = ev("set M0 15000; save -")
with open(f"{W}/x.ss") as fh:
    eq(o, fh.read(), "save -: the script on standard output")
r = subprocess.run([EXE, "-e", "run 0.05; plot time w1 to -"], capture_output=True)
out = r.stdout
i = out.find(b"\x89PNG")
eq((r.returncode, out[i:i + 4], out[-8:-4]), (0, b"\x89PNG", b"IEND"), "plot to -: a PNG on standard output")
rc, o, err = ev("run 0.05; plot time w1 to -.svg")
check(rc == 0 and o.startswith("<?xml") and o.rstrip().endswith("</svg>"), "plot to -.svg: the SVG")

# A run of 2 points (dt longer than the run) is drawn and exported.
rc, o, err = ev(f"set dt 1000; run 1; plot time w1 to {W}/two.png; export - t w1")
eq((rc, err), (0, ""), "dt 1000, run 1: plot time draws the 2 points")
eq([l.split(",")[0] for l in o.splitlines()], ["t [s]", "0", "1"], "the 2 points: 0 and 1 s")
check(os.path.getsize(f"{W}/two.png") > 1000, "the figure of 2 points was written")

shutil.rmtree(BASE, True)
done("test_files")
