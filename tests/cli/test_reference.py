"""doc/commands.md and doc/stickslip.1 are what the command table generates
(stickslip --print-reference md|man): a change to a command's usage, help or
options that was not written into them fails here."""
import os
import re
import sys

from sslib import EXE, SRC, check, run
import sslib

REGEN = "meson compile -C build reference"

for fmt, path in (("md", "doc/commands.md"), ("man", "doc/stickslip.1")):
    rc, out, err = run("--print-reference", fmt)
    check(rc == 0 and not err, f"--print-reference {fmt}: status {rc}, {err!r}")
    full = os.path.join(SRC, path)
    try:
        with open(full, encoding="utf-8") as f:
            have = f.read()
    except OSError as e:
        have = None
        check(False, f"{path}: {e}; write it with `{REGEN}`")
    if have is not None and have != out:
        a, b = have.splitlines(), out.splitlines()
        n = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
        check(False, f"{path} differs from what the command table generates (line {n + 1}:\n"
                     f"  file      {a[n] if n < len(a) else '<end>'!r}\n"
                     f"  generated {b[n] if n < len(b) else '<end>'!r});\n"
                     f"  write it again with `{REGEN}` and commit it")

# the page is well-formed roff: man renders it with every section
import shutil
import subprocess
if shutil.which("man"):
    p = subprocess.run(["man", "-l", os.path.join(SRC, "doc/stickslip.1")], capture_output=True,
                       env={**os.environ, "MANWIDTH": "80", "MAN_KEEP_FORMATTING": ""},
                       timeout=60)
    text = p.stdout.decode("utf-8", "replace")
    for sec in ("NAME", "SYNOPSIS", "DESCRIPTION", "OPTIONS", "COMMANDS", "FILES",
                "EXIT STATUS", "EXAMPLES"):
        check(f"\n{sec}\n" in text, f"man -l doc/stickslip.1: section {sec}")
    check(re.search(r"limitcycle\s+\[LABEL\]", text) and "--keep-going" in text,
          "the page has the commands and the program's options")
    warn = p.stderr.decode("utf-8", "replace")
    check("warning" not in warn, f"man -l doc/stickslip.1 warns: {warn}")

print(f"{sslib.checks} checks, {sslib.failures} failures")
sys.exit(1 if sslib.failures else 0)
