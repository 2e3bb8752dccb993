"""What a new user hit (issue 11, "Usability a user hit"): each behaviour
as the user meets it, through the program."""
import os
import re
import tempfile

from sslib import run, ev, eq, check, done, EXE

# ---- A failed run keeps the previous good run as the current one ----
rc, out, err = ev("run 2; set maxsteps 1; run 1; stats; limitcycle; export a.csv",
                  "--keep-going", cwd=tempfile.mkdtemp())
check("the previous run (run 2, 2001 points) stays the current one" in err,
      f"the failed run says the previous one stays: {err!r}")
check(re.search(r"output points +2001\n", out), f"stats are the 2 s run's: {out!r}")
check("Limit cycle M0=15300" in out, f"limitcycle works on the kept run: {err!r}")
# ...but with no good run before, the partial one is what there is.
rc, out, err = ev("set maxsteps 1; run 1; stats", "--keep-going")
check(re.search(r"partial +yes\n", out), f"without an earlier run the partial is kept: {out!r}")

done("test_usability")
