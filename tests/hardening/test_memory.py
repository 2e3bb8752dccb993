"""Issue 7: the REPL loop stays flat in memory over many thousands of
commands (peak RSS of 20 000 commands against 2 000), and a session of every
command family runs under valgrind memcheck with no error and no leak."""
import os
import resource
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "cli"))
from sslib import EXE, check, done  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def peak_rss_kb(n):
    cmds = "".join(f"set M0 {15000 + i % 500}; show M0; run 0.01; events 2\n" for i in range(n // 4))
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    p = subprocess.run([EXE, "-q", "-"], input=cmds.encode(), capture_output=True,
                       env=dict(os.environ, XDG_STATE_HOME=tempfile.mkdtemp()))
    check(p.returncode == 0, f"{n} commands: exit {p.returncode} {p.stderr[-300:]!r}")
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(after, before)  # ru_maxrss of children is the largest so far


with open(EXE, "rb") as f:
    # AddressSanitizer holds freed memory in quarantine (and valgrind cannot
    # run its builds): both measurements are made on the plain build only.
    sanitized = b"__asan_init" in f.read()
if sanitized:
    print("AddressSanitizer build: memory is measured in the plain build only")
else:
    small = peak_rss_kb(2000)
    large = peak_rss_kb(20000)
    print(f"peak RSS: {small} kB after 2 000 commands, {large} kB after 20 000")
    check(large - small < 4096, f"memory grows with the number of commands: {small} -> {large} kB")

vg = shutil.which("valgrind")
check(vg is not None, "valgrind is installed (scripts/debian-packages.txt)")
if vg and not sanitized:
    work = tempfile.mkdtemp()
    p = subprocess.run([vg, "--error-exitcode=99", "--leak-check=full",
                        "--errors-for-leak-kinds=definite,indirect",
                        "--show-leak-kinds=definite,indirect",
                        "--suppressions=" + os.path.join(HERE, "valgrind.supp"),
                        EXE, "-q", os.path.join(HERE, "session.ss")],
                       cwd=work, capture_output=True, timeout=900)
    err = p.stderr.decode()
    summary = [l for l in err.splitlines() if "ERROR SUMMARY" in l or "definitely lost" in l or
               "indirectly lost" in l]
    print("\n".join(summary))
    check(p.returncode == 0, f"valgrind: exit {p.returncode}\n{err[-3000:]}")
    # Issue 11 item 6: a sweep point whose transient ends with fewer than 3
    # output points skips the cycle analysis; it must not free an
    # uninitialised cycle.  The command itself fails (every transient
    # failed): valgrind's own exit code 99 is what must not appear.
    p = subprocess.run([vg, "--error-exitcode=99",
                        "--suppressions=" + os.path.join(HERE, "valgrind.supp"),
                        EXE, "-q", "-e", "set maxsteps 1; sweep M0 15000 15000 1 transient 1 threads 1"],
                       cwd=work, capture_output=True, timeout=900)
    err = p.stderr.decode()
    check(p.returncode != 99 and "ERROR SUMMARY: 0 errors" in err,
          f"valgrind on a sweep whose transient stops at maxsteps: exit {p.returncode}\n{err[-3000:]}")
done("memory")
