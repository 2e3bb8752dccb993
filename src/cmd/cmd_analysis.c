/* The analysis commands: characteristic, equilibria, limitcycle, sweep,
 * fatigue.  Each parses its words (cmd_args.h), calls the analysis library
 * (stickslip/analysis.h), prints tables with units, keeps the result in the
 * session's store (cmd_results.h) for plot and report, records itself in the
 * journal for `save` (cmd_journal.h), and optionally writes the result to `to FILE.csv` or `to
 * FILE.json` (atomically; the format from the extension) from its field
 * table (cmd_emit.h).  This file is the family's table with the help texts; the
 * commands are in cmd_char.c (characteristic, equilibria), cmd_cycle.c
 * (limitcycle), cmd_sweep.c and cmd_sweep_out.c (sweep), cmd_fatigue.c (fatigue). */
#include <stddef.h>

#include "cmd_analysis.h"

/* ---- The table ------------------------------------------------------------------- */


/* What each command accepts, word by word (cmd.h), for completion: the
 * option tables the commands parse with (cmd_analysis.h). */
static const cmd_opt to_opts[] = {
    CMD_OPT_TO("also writes one row per eigenvalue (.csv) or the states with their eigenvalues "
               "(.json)"),
    CMD_OPT_END};
static const cmd_syntax char_syntax[] = {{NULL, "", NULL, ana_char_opts}, {NULL, NULL, NULL, NULL}};
static const cmd_syntax eq_syntax[] = {{NULL, "", NULL, to_opts}, {NULL, NULL, NULL, NULL}};
static const cmd_syntax cycle_syntax[] = {{NULL, "[ text", NULL, ana_cycle_opts},
                                          {NULL, NULL, NULL, NULL}};
static const cmd_syntax sweep_syntax[] = {
    {NULL, "param num num num [ param num num num", NULL, ana_sweep_opts}, {NULL, NULL, NULL, NULL}};
static const cmd_syntax fatigue_syntax[] = {{NULL, "[ torque", NULL, ana_fatigue_opts},
                                            {NULL, NULL, NULL, NULL}};

static const cmd_def cmds[] = {
    {"characteristic", "characteristic [paper|exact] [setmotor] [to FILE.csv|FILE.json]",
     "the tangent construction M, I, R, k0, M0, Km (paper eqs 1-9)",
     "Computes the construction on the friction curve M_t(w) = r Q tau(r w - v) of the\n"
     "wheel rate w (rad/s): the maximum M (adhesion limit), the inflection I of the\n"
     "descending branch, the tangent at I (slope Nms/rad, intercept Nm), its value m_R\n"
     "(Nm) at R on w = v/r, the slope k0 of the line RM (Nms/rad), and the limiting\n"
     "motor line M0 = 2 m_R/u (Nm), Km = 2 k0/u^2 (Nms/rad).\n"
     "With no option it prints three columns: exact (full precision), paper-rounded (the\n"
     "paper's rounding of the abscissas to 0.01 rad/s, which reproduces its numbers) and\n"
     "the values the paper prints (only for the paper's Q, r, v, u and friction law),\n"
     "with the reason for each difference (k0 moves 10% with the rounding; eq 2's\n"
     "intercept 188223 is a typo for 186223).\n"
     "Fails with a clear message when the curve has no maximum or inflection (a = 0,\n"
     "c = 0: tau never decreases).\n"
     "On a drive description (drive load) the exact construction per contact, on\n"
     "its own law, radius and load, in its own wheel's rate: r Q, M, I, the tangent,\n"
     "m_R and k0; and where the contact's part has one motor and rolls, the ratio N\n"
     "of the motor's rolling rate to the wheel's, the number n of the part's\n"
     "contacts, and the limiting line as that motor sees it, M0 = n m_R / N and\n"
     "Km = n k0 / N^2 (the paper's 2 m_R / u and 2 k0 / u^2; doc/model.md section\n"
     "7.3).  to FILE.csv: a row per contact and quantity; .json a record per contact.\n"
     "Example:\n"
     "  characteristic\n"
     "  characteristic paper setmotor\n"
     "  characteristic to char.json\n"
     "  drive load split-adhesion; characteristic\n",
     cmd_characteristic, NULL, CMD_ARG_FILE, char_syntax},
    {"equilibria", "equilibria [to FILE.csv|FILE.json]",
     "every steady rolling state, its eigenvalues and stability",
     "Finds every state where both wheels roll at the same constant slip s (m/s): the\n"
     "motor line (u/2)(M0 + Km u s/r) equals the friction torque r Q tau(s), forward\n"
     "(s > 0), backward (s < 0) and stuck (s = 0, when the torque stays inside the\n"
     "static bound).  For each: slip, wheel and rotor rate (rad/s), the branch of the\n"
     "characteristic (ascending, descending, flat, stuck), friction and motor torque,\n"
     "the residual of the balance and the axle torque (Nm); then the eigenvalues of the\n"
     "linearised drive (relative coordinates, rigid-body mode removed: Re, Im in 1/s,\n"
     "frequency in Hz, damping ratio) and the verdict: stable when every Re < 0.\n"
     "Says so plainly when there is no steady state.\n"
     "On a drive description (drive load): every steady state at constant speed, found\n"
     "part by part of the network (each part's contacts at one common slip, the root\n"
     "of its rigid motion's balance on a log grid 1e-9 .. 50 m/s each side, refined;\n"
     "two parts on one converter scanned together), the stuck states where the\n"
     "contacts' static bounds hold the motors' torque (each contact at the same\n"
     "fraction of its bound), and on a bogie one wheelset stuck while the other\n"
     "slides; each with its contacts' modes, slips and torques and its eigenvalues\n"
     "(a held coordinate's left out); the verdict stable, unstable, centre (the\n"
     "largest Re zero within 1e-9 of the largest eigenvalue, each eigenvalue there an\n"
     "undamped oscillation: neutral, a disturbance neither grows nor decays) or\n"
     "neutral (a zero eigenvalue there: a free drift).  to\n"
     "FILE.csv: a row per state with each contact's mode, slip and torque; .json the\n"
     "states with their contacts and eigenvalues.\n"
     "Example:\n"
     "  equilibria\n"
     "  set M0 8000 Km -1000; equilibria     # three states on the rise and the tail\n"
     "  drive load bogie; set M0 2000; equilibria\n",
     cmd_equilibria, NULL, CMD_ARG_FILE, eq_syntax},
    {"limitcycle",
     "limitcycle [LABEL] [until TMAX] [from run|start] [section stick|level] [wheel N|NAME] "
     "[level Z] [tol TOL] [as NAME] [to FILE.csv|FILE.json]",
     "the periodic orbit by shooting: period, multipliers, stability, amplitudes",
     "Finds the periodic orbit the drive settles on by Newton shooting on a Poincare\n"
     "section: a short transient from the start state (the last run's end when the\n"
     "last complete run has the current parameters, else the parameters' initial\n"
     "state) gives the section and a first guess; Newton on the section map, with the\n"
     "variational equations integrated through the events (saltation matrices at\n"
     "stick and break-away), converges on an orbit of 1 or 2 returns, stable or not.\n"
     "Prints the period (s) and frequency (Hz), the Floquet multipliers (the trivial\n"
     "one along the flow, the free ones that decide stability, those a stuck phase\n"
     "locks at 0), the share of the period each wheel is stuck, the events of one\n"
     "period, peak |Mshaft| and the min, max and mean of every series on the period\n"
     "(extremes on the integrator's dense output).\n"
     "  LABEL   name the cycle is kept under for plot, fatigue and report (default\n"
     "          M0=VALUE); the same label replaces the earlier one; the last 8\n"
     "          labels are kept\n"
     "  as NAME keeps it under NAME until drop NAME (show results; compare it with\n"
     "          another cycle: compare NAME1 NAME2)\n"
     "On a description (drive load NAME) the same shooting works on its network,\n"
     "any number of contacts and inertias: `wheel NAME` names the section by the\n"
     "description's names, a contact (or its number) for its stick entries, or with\n"
     "`section level` a contact's wheel or any inertia (a rotor, a gear wheel) whose\n"
     "rate crosses `level Z` (rad/s above its rolling rate) upward; without them the\n"
     "first contact that sticks twice on the transient, else the first contact's\n"
     "level.  It starts from the rolling state (`from run`: the last run's end) and\n"
     "prints the multipliers of the reduced monodromy (one angle less per rolling\n"
     "part), each contact's stuck share and entries, the events by contact name and\n"
     "the range of every series of the description (w.INERTIA, LINK.twist, LINK.M,\n"
     "CONTACT.s .tau .Mt, MOTOR.M); to FILE writes its series (.csv) or all of it\n"
     "(.json: the contacts, coordinates, section state and events by name), plot\n"
     "multipliers draws its multipliers; `as` works on the paper's drive only.\n"
     "Without a cycle the command fails and says what it found: an oscillation that\n"
     "decays (by how much per return), a motion that does not move on the transient\n"
     "(or a transient too short to tell), a level the motion never crosses, or\n"
     "irregular motion (the spread of its returns, its Lyapunov exponent).\n"
     "Example:\n"
     "  run 3; limitcycle\n"
     "  set M0 17000; limitcycle M0=17000 from start to cycle17000.json\n"
     "  limitcycle wheel 2 section level\n"
     "  drive load quill; limitcycle section level wheel rotor\n",
     cmd_limitcycle, NULL, CMD_ARG_NONE, cycle_syntax},
    {"sweep",
     "sweep PARAM FROM TO N [PARAM2 FROM2 TO2 N2 | follow [up|down|both]] [transient T [settle "
     "TS]] [series S...] [peaks S [returns K]] [threads K] [shard K/N] [points LIST] "
     "[boundary TOL] [track largest|least|most] [as NAME] [to FILE]",
     "equilibria and stability over a parameter range or a 2-D map",
     "Computes the equilibria and their stability at N points from FROM to TO (the\n"
     "parameter's unit, evenly spaced, both ends included; N = 1 computes FROM only).\n"
     "A second PARAM2 FROM2 TO2 N2 gives a stability map (PARAM fastest).  Each point\n"
     "prints the number of states and of stable ones, the tracked state (by default the\n"
     "sliding state of largest slip; track least|most picks the least or most stable)\n"
     "with its slip, sigma = its largest real part (1/s), the frequency of that mode\n"
     "(Hz) and the verdict: stable when any state there is stable (the note names it\n"
     "when it is not the tracked one).  A map also prints a character map (S: a stable\n"
     "state exists, U: every state is unstable).\n"
     "A fold is printed with the pair of states that appears or vanishes (no state\n"
     "changes stability there), a stability boundary with the mode's frequency.\n"
     "At a terminal a progress line is shown; Ctrl-C stops the sweep and keeps the\n"
     "points done, marked partial.\n"
     "sweep PARAM FROM TO N follow [up|down|both] follows the attractor instead: up\n"
     "starts at FROM from the initial state, and each next point starts from the\n"
     "previous point's attractor (its cycle's section state, else the end of its\n"
     "transient); down the same from TO; both (the default) does both, so that\n"
     "hysteresis shows.  Each point runs a T s transient (transient T, default 5),\n"
     "then shoots for a periodic orbit from its end (as basin does): a stable cycle\n"
     "(period, w1 range, |mu|), the steady state, or irregular.  Prints a row per\n"
     "point with its direction and where each direction jumps to another attractor.\n"
     "Following is sequential: threads do not split a direction; the two directions\n"
     "run on two threads (threads 1: one after the other).  to FILE: .csv (a row per\n"
     "point: direction, index, PARAM, attractor, period, freq, w1 and Mshaft min/max,\n"
     "mu_max, sticks, slip, lyapunov, unstable_period, message) or .json.  plot sweep\n"
     "then draws up and down.  first K (first KUP,KDOWN with both) computes only the\n"
     "first K points of each direction: save writes an interrupted follow so, to\n"
     "replay the points it computed.\n"
     "peaks S [returns K] makes an orbit diagram: after each point's transient the run\n"
     "goes on until it has found K (default 64) maxima of S on the attractor (exact on\n"
     "the integrator's dense output; at most 10 T s more); the table's column S peaks\n"
     "gives distinct/all of them (1: a cycle with one maximum, a few: a periodic\n"
     "window, many: irregular motion), the CSV has them in K columns S_peak1.., the\n"
     "JSON in each point's peaks; plot sweep draws them as points.\n"
     "On a drive description PARAM is one of its parameters (ELEMENT.KEY or an alias:\n"
     "axle.c, M0) and series are its own (show lists them; default the first\n"
     "inertia's rate and the first shaft's torque); each point's states are\n"
     "equilibria's on the description, slip the first part's; stuck 1 and 2 are its\n"
     "first two contacts' (on the output points), the period the mean time between\n"
     "the first contact's stick entries after settle (* when they differ by more\n"
     "than 1e-3 of it); the file records the drive, and merge refuses shards of\n"
     "another drive.  follow works on a description as on the paper's drive (the\n"
     "attractor by the description's transients and cycles, its steady states\n"
     "equilibria's; w and dM its first contact's rate and first shaft's torque;\n"
     "not yet first K or to FILE).  peaks S takes any series of its state (w.X,\n"
     "LINK.twist, LINK.M, a contact's s, tau, Mt, a motor's M), its maxima found on\n"
     "the integrator's dense output as on the paper's drive; plot sweep draws a\n"
     "description's sweep (the attractor's min/max or those maxima, and sigma; its\n"
     "steady states are not drawn above).  The boundary search is the paper's\n"
     "drive's only so far (branch steady bisects a description's changes of\n"
     "stability).\n"
     "Example:\n"
     "  sweep M0 15000 16000 5\n"
     "  sweep M0 14000 17000 4 Km -12000 -8000 3 threads 2\n"
     "  sweep M0 15000 17000 3 transient 2 settle 1 series w1 Mshaft to sweep.csv\n"
     "  sweep M0 15000 15100 2 follow up transient 1\n"
     "  sweep M0 15140 15240 5 peaks w1 returns 16 transient 2; plot sweep to o.png\n"
     "  drive load paper-damped; sweep axle.c 0 2000 3 M0 15000 15300 3\n",
     cmd_sweep, NULL, CMD_ARG_PARAM, sweep_syntax},
    {"fatigue",
     "fatigue [SERIES] [cycle|run|from T0 to T1] [k K] [Sref MPA] [Nref N] [d METRES] "
     "[bins N] [as NAME] [to FILE.csv|FILE.json]",
     "rainflow count and Miner damage of the axle torque",
     "Counts the cycles of a torque series (default Mshaft, Nm) by rainflow (ASTM\n"
     "E1049) and sums Miner's damage on an S-N curve N = Nref (Sref/S)^k of the shear\n"
     "stress range S = 16 M/(pi d^3) in a solid round axle, over a window: the last\n"
     "limit cycle, the last run or a part of it.\n"
     "Prints the cycles per range bin with their stress range\n"
     "(MPa) and damage, the total, the damage per second and the life in hours.\n"
     "S-N defaults: k = 5, Sref = 100 MPa at Nref = 2e6, d = 0.16 m, no endurance\n"
     "limit (IIW shear curve): placeholders, not a real axle's data.\n"
     "Example:\n"
     "  run 3; limitcycle; fatigue\n"
     "  fatigue run k 3 Sref 80 d 0.18 bins 5\n",
     cmd_fatigue, NULL, CMD_ARG_SERIES, fatigue_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_analysis = {"analysis", "Analysis", cmds};
