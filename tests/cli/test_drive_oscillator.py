"""share/drives/oscillator.drive, the textbook stick-slip oscillator, against
its closed form (the reference is independent of the integrator).

A wheel of inertia J on a torsional spring k to the frame stands on the rail,
which passes under it at v (radius r, load Q); Coulomb's law: a stuck contact
holds while |k th| <= r Q mu_s, a sliding one carries r Q mu_k.  Stuck, the
wheel turns with the rail at W = v / r and winds the spring up to
th_s = r Q mu_s / k; there it breaks away and slides (th' < W) with
J th'' = -k th + r Q mu_k: a harmonic arc of w = sqrt(k / J) about
th_k = r Q mu_k / k, which starts at th_s - th_k = D with the rate W:

    th - th_k = A cos(w t + p),  A = sqrt(D^2 + (W / w)^2),  tan p = -W / (w D)

The slip ends when th' comes back to W, at w t + p = pi - p: the slip phase
lasts t_slip = (pi + 2 atan(W / (w D))) / w and ends at th_k - D, inside the
bound (mu_k < mu_s): the wheel sticks and winds up again over 2 D at W,
t_stick = 2 D / W.  So the stick-slip cycle has

    T = 2 D / W + (pi + 2 atan(W / (w D))) / w
    twist from th_k - A to th_k + A, rate from -A w (mid-slip) to W (stuck)

From rest the first arc (about th_k, amplitude th_k, th_k w > W here) reaches
the rail's rate and sticks; from the first break-away on the motion is that
cycle exactly.  Checked from the events log (each phase's length) and from
the exported twist and rate (their extremes on a fine grid), to the
integrator's tolerance (rtol 1e-8: the event times to 1e-9 s)."""
import csv
import io
import math
import re

from sslib import check, done, eq, ev

J, k, r, Q, mu_s, mu_k, v = 20.0, 5e4, 0.5, 1e4, 0.3, 0.2, 0.2


def closed_form(J, k, r, Q, mu_s, mu_k, v):
    w, W = math.sqrt(k / J), v / r
    D = r * Q * (mu_s - mu_k) / k
    th_k = r * Q * mu_k / k
    A = math.hypot(D, W / w)
    t_slip = (math.pi + 2 * math.atan(W / (w * D))) / w
    t_stick = 2 * D / W
    return dict(T=t_slip + t_stick, t_slip=t_slip, t_stick=t_stick, th_k=th_k, A=A, w=w)


def events(out):
    """(t, event) rows of `events`."""
    return [(float(m.group(1)), m.group(2))
            for m in re.finditer(r"^\s+(\S+)\s+rail\s+(stick|break-away|arm)\s", out, re.M)]


# ---- the shipped description, as written ------------------------------------------
st, out, err = ev("drive show oscillator")
eq(st, 0, f"drive show oscillator status ({err})")
check(re.search(r"rail: mu_s = 0\.3, mu_k = 0\.2", out), f"the Coulomb law is shown:\n{out}")
fn = re.search(r"^\s+sliding\s+1\s+(\S+)", out, re.M)
check(fn and abs(float(fn.group(1)) - math.sqrt(k / J) / (2 * math.pi)) < 1e-4,
      f"its one mode is sqrt(k/J)/2pi = {math.sqrt(k / J) / (2 * math.pi):.4f} Hz:\n{out}")


def measure(sets="", T=1.2, cf=None):
    cmds = "drive load oscillator; set dt 1e-5" + (f"; set {sets}" if sets else "") + \
        f"; run {T}; events; export - t w.wheel spring.twist rail.mode"
    st, out, err = ev(cmds)
    eq(st, 0, f"run on the oscillator ({sets}) status: {err}")
    evs = events(out)
    br = [t for t, e in evs if e == "break-away"]
    sk = [t for t, e in evs if e == "stick"]
    check(len(br) >= 4 and len(sk) >= 4, f"{sets}: several stick-slip cycles: {evs[:8]}")
    if len(br) < 4:
        return
    # periods between break-aways, the slip phases (break-away to stick) and the stick phases
    periods = [b - a for a, b in zip(br, br[1:])]
    slips = [next(s for s in sk if s > b) - b for b in br[:-1]]
    sticks = [next(b for b in br if b > s) - s for s in sk if s < br[-1]][1:]
    for x in periods:
        check(abs(x - cf["T"]) < 1e-8, f"{sets}: period {x!r} s, closed form {cf['T']!r} s")
    for x in slips:
        check(abs(x - cf["t_slip"]) < 1e-8, f"{sets}: slip phase {x!r}, closed form {cf['t_slip']!r}")
    for x in sticks:
        check(abs(x - cf["t_stick"]) < 1e-8,
              f"{sets}: stick phase {x!r}, closed form {cf['t_stick']!r}")
    # the amplitude: the twist and the rate over the cycles after the first break-away
    rows = list(csv.reader(io.StringIO(out[out.index("t [s],"):])))[1:]
    tw = [float(x[2]) for x in rows if float(x[0]) > br[0]]
    wr = [float(x[1]) for x in rows if float(x[0]) > br[0]]
    A, th_k, w = cf["A"], cf["th_k"], cf["w"]
    # the grid (dt 1e-5 s) misses a peak by at most (w dt / 2)^2 / 2 = 3e-8 of it;
    # the integrator's error (rtol 1e-8) on the rate's trough is about 1e-7
    W = v_of(sets) / r
    for got, want, what in ((max(tw), th_k + A, "largest twist"), (min(tw), th_k - A, "smallest twist"),
                            (max(wr), W, "largest rate"), (min(wr), -A * w, "smallest rate")):
        check(abs(got - want) < 5e-7 * abs(want),
              f"{sets}: {what} {got!r}, closed form {want!r} (rel. {abs(got - want) / abs(want):.2g})")
    # stuck: exactly the rail's rate
    stuck = [float(x[1]) for x in rows if x[3] == "0"]
    check(stuck and all(abs(x - v_of(sets) / r) < 1e-12 for x in stuck),
          f"{sets}: stuck at v/r")


def v_of(sets):
    m = re.search(r"\bv (\S+)", sets)
    return float(m.group(1)) if m else v


measure(cf=closed_form(J, k, r, Q, mu_s, mu_k, v))
# other values through set (the aliases of the description): a stiffer spring,
# a smaller jump from static to kinetic, a slower rail
measure("k 8e4 mu_k 0.25 v 0.15", T=1.0, cf=closed_form(J, 8e4, r, Q, mu_s, 0.25, 0.15))

# the law's checks: mu_k above mu_s is refused by name, the drive unchanged
st, out, err = ev("drive load oscillator; set mu_k 0.4")
check(st != 0 and "mu_k = 0.4 is above mu_s = 0.3" in err, f"mu_k > mu_s refused: {err}")
done("cli_drive_oscillator")
