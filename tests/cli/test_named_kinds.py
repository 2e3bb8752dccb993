"""as NAME for branch steady, branch hopf, basin and sweep ... follow, and the
figures that draw one result by name or several: plot map|basin|multipliers
of NAME and of A B (issue 26, "Results side by side"); save replays them."""
import os
import tempfile

import pngimg
from sslib import check, done, eq, ev

d = tempfile.mkdtemp()
os.chdir(d)


def read(path):
    with open(path, "rb") as f:
        return f.read()


# ---- as NAME keeps each beside the others, with the parameters they differ in --------
rc, out, err = ev("branch steady M0 10000 20000 as bs1; set Km -8000; "
                  "branch steady M0 10000 20000 as bs2 to bs2.csv; plot branch to pb0.png; "
                  "branch hopf M0 Km -30000 -2000 2 as bh; "
                  "sweep M0 15200 15400 2 follow transient 0.5 as fo to fo.csv; plot sweep to ps0.png; "
                  "show results; export bs2e.csv of bs2; export foe.csv of fo; "
                  "sweep M0 15000 16000 2 as sw; branch steady M0 10000 12000 as bs3; "
                  "plot sweep of fo to ps1.png; plot branch of bs2 to pb1.png")
eq(rc, 0, f"as NAME for branch steady, hopf, follow ({err})")
rows = {l.split()[0]: l for l in out.splitlines() if l.startswith("  b") or l.startswith("  fo")}
check(set(rows) >= {"bs1", "bs2", "bh", "fo"}, f"show results lists the four ({out})")
check(rows.get("bs1", "").rstrip().endswith("-10000") and rows.get("bs2", "").rstrip().endswith("-8000"),
      f"show results: the Km each was continued with ({out})")
check("branch-steady  steady states in M0, 1 branch" in out and "Hopf points in M0 over Km, 2 rows" in out,
      f"show results describes them ({out})")
check(os.path.exists("bs2.csv"), "as NAME with to FILE after it: the file is written")
check(read("bs2.csv") == read("bs2e.csv") and read("fo.csv") == read("foe.csv"),
      "export FILE.csv of NAME: what the command's to FILE.csv wrote")
check(read("ps0.png") == read("ps1.png") and read("pb0.png") == read("pb1.png"),
      "plot sweep of FOLLOW and plot branch of STEADY after others: the named one's figure")
for cmd, want in [("sweep M0 15200 15400 2 follow transient 0.5 as fo; sweep M0 15000 16000 2 "
                   "as sw; plot sweep of fo sw to x.png",
                   "'fo' is a following sweep: plot sweep of fo draws it alone"),
                  ("branch steady M0 10000 12000 as bs1; branch steady M0 12000 14000 as bs2; "
                   "plot branch of bs1 bs2 to x.png", "2 steady and 0 of cycles named")]:
    rc, out, err = ev(cmd)
    check(rc == 1 and want in err and not os.path.exists("x.png"), f"{cmd}: refused ({err})")
rc, out, err = ev("branch steady M0 10000 20000 as 1bad")
check(rc == 1 and "name '1bad'" in err, f"a bad name is refused ({err})")

# ---- plot map|multipliers|basin of NAME: the named one, not the last ------------------
MAP = "sweep M0 14000 16000 3 Km -12000 -8000 3 as mp"
rc, out, err = ev(MAP + "; plot map to m1.png; sweep M0 14000 16000 3 as line; "
                  "plot map of mp to m2.png; limitcycle from start as c1; plot multipliers to u1.png; "
                  "set M0 17000; limitcycle from start as c2; plot multipliers of c1 to u2.png; "
                  "plot multipliers to u3.png")
eq(rc, 0, f"plot ... of NAME ({err})")
check(read("m1.png") == read("m2.png"), "plot map of mp after another sweep: mp's map, the same figure")
check(read("u1.png") == read("u2.png") and read("u2.png") != read("u3.png"),
      "plot multipliers of c1 after c2: c1's multipliers, not the last cycle's")
rc, out, err = ev(MAP + "; sweep M0 14000 16000 3 as line; plot map to x.png")
check(rc == 1, f"plot map without of: the last sweep is not a map ({err})")
rc, out, err = ev(MAP + "; sweep M0 14000 16000 3 as line; plot map of line to x.png")
check(rc == 1 and "'line' is a sweep of one parameter (M0): plot sweep of line draws it" in err,
      f"plot map of a 1-D sweep: refused by name ({err})")
rc, out, err = ev(MAP + "; plot map of mp mp to x.png")
check(rc == 1 and "'mp' is named twice" in err, f"({err})")

SKY, VER, BLUE = b"\x56\xb4\xe9", b"\xd5\x5e\x00", b"\x00\x72\xb2"


def has_colour(img, c, y0, y1, x1):
    """Whether colour c (RGB bytes) is a pixel in rows y0..y1, columns 0..x1."""
    _, _, rows = img
    for r in rows[y0:y1]:
        r = r[:3 * x1]
        i = r.find(c)
        while i >= 0 and i % 3:
            i = r.find(c, i + 1)
        if i >= 0:
            return True
    return False


# ---- plot map|basin|multipliers of A B: several in one figure ----------------------
# mp has stable and self-excited points; with c = 300 the same grid is stable
# everywhere (mq): the top panel holds both colours, the bottom one sky blue only
rc, out, err = ev(MAP + "; set c 300; sweep M0 14000 16000 3 Km -12000 -8000 3 as mq; "
                  "sweep M0 14000 16000 2 c 5 6 2 as mc; plot map of mp mq to mm.png size 600x400 dpi 75; "
                  "plot map of mp mq to ms.png sigma size 600x400 dpi 75; plot list; save m.ss")
eq(rc, 0, f"plot map of mp mq ({err})")
img = pngimg.read("mm.png")
w, h, _ = img
check(has_colour(img, SKY, 40, h // 2 - 20, w // 2) and has_colour(img, VER, 40, h // 2 - 20, w // 2),
      "plot map of mp mq: the top panel (mp) has stable and self-excited cells")
check(has_colour(img, SKY, h // 2 + 20, h - 60, w // 2) and
      not has_colour(img, VER, h // 2 + 20, h - 60, w // 2),
      "plot map of mp mq: the bottom panel (mq, c = 300) is stable everywhere")
check("top mp: c = 5.69" in out and "bottom mq: c = 300" in out,
      f"the caption names each panel by name and differing parameter ({out})")
with open("m.ss") as f:
    saved = f.read()
check("plot map of mp mq to mm.png" in saved, f"save keeps plot map of mp mq ({saved})")
os.rename("mm.png", "mm-was.png")
rc, out, err = ev("load m.ss")
check(rc == 0 and read("mm.png") == read("mm-was.png"), f"save replays plot map of mp mq ({err})")
for cmd, want in [
        ("plot map of mp mc to x.png", "'mc' is a map over M0 and c, 'mp' over M0 and Km: maps "
                                       "side by side share their two parameters"),
        ("sweep M0 14000 16000 3 as line; plot map of mp line to x.png",
         "'line' is a sweep of one parameter (M0): plot sweep of line draws it")]:
    rc, out, err = ev(MAP + "; set c 300; sweep M0 14000 16000 3 Km -12000 -8000 3 as mq; "
                      "sweep M0 14000 16000 2 c 5 6 2 as mc; " + cmd)
    check(rc == 1 and want in err and not os.path.exists("x.png"), f"{cmd}: refused ({err})")

rc, out, err = ev("limitcycle from start as c1; set M0 17000; limitcycle from start as c2; "
                  "plot multipliers of c1 c2 to uu.png size 600x400 dpi 75; plot list; "
                  "sweep M0 14000 16000 2 as sw; plot multipliers of c1 sw to x.png")
check(rc == 1 and "'sw' is a sweep: plot multipliers draws a cycle or a branch-cycle" in err,
      f"plot multipliers of a cycle and a sweep: refused ({err})")
img = pngimg.read("uu.png")
check(has_colour(img, BLUE, 0, img[1], img[0] // 2) and has_colour(img, VER, 0, img[1], img[0] // 2),
      "plot multipliers of c1 c2: c1's multipliers blue, c2's vermillion on the plane")
check("blue c1: M0 = 15300 Nm" in out and "vermillion c2: M0 = 17000 Nm" in out,
      f"plot multipliers of c1 c2: the caption names each by colour, name and M0 ({out})")
rc, out, err = ev("sweep M0 14000 16000 2 as sw; plot onset of sw to x.png")
check(rc == 1 and "'sw' is a sweep, not a" in err, f"plot onset of a sweep: refused ({err})")
rc, out, err = ev(MAP + "; plot basin of mp to x.png")
check(rc == 1 and "'mp' is a sweep, not a basin" in err, f"({err})")

BAS = ("set M0 15000; basin twist -3e-3 5e-3 3 w1 2.8 3.4 2 around steady transient 0.5 as ba; "
       "plot basin to b1.png; set M0 15300; basin twist -3e-3 5e-3 2 w1 2.8 3.4 2 transient 0.5")
rc, out, err = ev(BAS + " as bb; plot basin of ba to b2.png; plot basin to b3.png; "
                  "plot basin of ba bb to bb.png size 600x400 dpi 75; plot list; save s.ss")
eq(rc, 0, f"basin as NAME ({err})")
check(read("b1.png") == read("b2.png") and read("b2.png") != read("b3.png"),
      "plot basin of ba after another basin: ba's map")
img = pngimg.read("bb.png")
w, h, _ = img
check(has_colour(img, SKY, 40, h // 2 - 20, w // 2) and not has_colour(img, VER, 40, h // 2 - 20, w // 2),
      "plot basin of ba bb: the top panel (ba, M0 = 15000) all steady rolling (sky blue)")
check(has_colour(img, VER, h // 2 + 20, h - 60, w // 2) and
      not has_colour(img, SKY, h // 2 + 20, h - 60, w // 2),
      "plot basin of ba bb: the bottom panel (bb, M0 = 15300) all the cycle (vermillion)")
check("top ba: M0 = 15000 Nm: Basins" in out and "bottom bb: M0 = 15300 Nm: Basins" in out,
      f"plot basin of ba bb: the caption names each panel ({out})")
rc, out, err = ev(BAS + " as bb; basin w1 2.8 3.4 2 twist -3e-3 5e-3 2 transient 0.5 as bw; "
                  "plot basin of ba bw to x.png")
check(rc == 1 and "'bw' is a basin over w1 and twist, 'ba' over twist and w1" in err,
      f"plot basin of basins over other coordinates: refused ({err})")

# ---- save replays them: the same figures -----------------------------------------
with open("s.ss") as f:
    saved = f.read()
check("around steady transient 0.5 as ba" in saved and "plot basin of ba to b2.png" in saved,
      f"save: the named basin and the figure drawn from it ({saved})")
os.rename("b2.png", "b2-was.png")
rc, out, err = ev("load s.ss")
eq(rc, 0, f"the saved session replays ({err})")
check(read("b2.png") == read("b2-was.png"), "the replayed plot basin of ba: the same figure")
done("test_named_kinds")
