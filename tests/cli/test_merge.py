"""merge: the shards of a sweep and of a map joined into the whole grid give
the unsharded command's CSV and JSON byte for byte (the boundary searched
again across the shards' edges), plot and report work on the result, and
merge refuses, naming the file and what is wrong, a missing shard (with the
command that computes it, run here), a duplicate, another parameter set,
command, build or number of shards, an interrupted shard, CSV and non-JSON
files; nothing changes in the session when it refuses."""
import json
import os
import shlex
import tempfile

from sslib import ev, eq, check, first_line, done, run

TMP = tempfile.mkdtemp()


def path(name):
    return os.path.join(TMP, name)


def read(name):
    with open(path(name), "rb") as f:
        return f.read()


def shards(cmd, n, prefix, pre=""):
    for k in range(1, n + 1):
        rc, o, err = ev(f"{pre}{cmd} shard {k}/{n} threads 1 to {path(f'{prefix}{k}.json')}")
        eq((rc, err), (0, ""), f"{prefix} shard {k}/{n}: status")


# ---- a 1-D sweep with transients: 7 points in 4 shards (0 | 1 2 | 3 4 | 5 6);
# the stability boundary at 15138.6 Nm lies between points 2 and 3, across the
# edge of shards 2 and 3: neither shard finds it, the merge must.
SW = "sweep M0 14000 17000 7 transient 0.3 settle 0.1 series w1 Mshaft"
rc, o, err = ev(f"{SW} threads 2 to {path('whole.json')}; {SW} to {path('whole.csv')}")
eq((rc, err), (0, ""), "the unsharded sweep: status")
shards(SW, 4, "p")
P = [path(f"p{k}.json") for k in (1, 2, 3, 4)]
for k in (2, 3):
    with open(P[k - 1]) as f:
        eq(json.load(f)["boundaries"], [], f"shard {k}/4 alone finds no boundary (it lies on its edge)")
rc, out, err = ev(f"merge {P[2]} {P[0]} {P[3]} {P[1]} to {path('m.json')}; "
                  f"merge {path('p*.json')} to {path('m.csv')}", )
eq((rc, err), (0, ""), "merge of the sweep: status")
eq(read("m.json"), read("whole.json"), "the merged JSON is the unsharded sweep's, byte for byte")
eq(read("m.csv"), read("whole.csv"), "the merged CSV is the unsharded sweep's, byte for byte")
J = json.loads(read("m.json"))
eq((J["shard"], J["first"], J["count"], J["total"]), ([1, 1], 0, 7, 7), "the merged JSON: one part of 7 points")
eq(len(J["boundaries"]), 1, "the merge finds the boundary across the shards' edge")
check(J["boundaries"] and abs(J["boundaries"][0]["x"] - 15138.61) < 0.01,
      f"the boundary at 15138.61 Nm: {J['boundaries']}")
eq((J["command"], J["params"]["Q"], J["params"]["friction"]), (SW, 82000, "exact"),
   "the JSON names the command (without shard, threads, to) and every parameter")
check(J["build"].startswith("stickslip "), f"the JSON names the build: {J['build']!r}")
check("Merged 4 shards of " + SW + ": 7 points (7 x 1), 3 with a stable state, 0 failed" in out,
      f"merge says what it merged: {out!r}")
check("1 stability boundary, 0 folds (M0 = 15138.6" in out, f"merge names the boundary: {out!r}")

# plot sweep draws the merged sweep as it draws the unsharded one
rc, o, err = ev(f"merge {path('p*.json')}; plot sweep to {path('m.svg')}")
eq((rc, err), (0, ""), "plot sweep after merge")
rc, o, err = ev(f"{SW}; plot sweep to {path('w.svg')}")
eq(read("m.svg"), read("w.svg"), "plot sweep of the merged sweep = of the unsharded one (SVG bytes)")

# ---- an orbit diagram (sweep ... peaks S returns K): 3 points in 2 shards; the
# maxima travel through the JSON shards into the merged files
OD = "sweep M0 15200 15300 3 peaks w1 returns 6 transient 2"
rc, o, err = ev(f"{OD} to {path('od.json')}; {OD} to {path('od.csv')}; plot sweep to {path('od.svg')}")
eq((rc, err), (0, ""), "the unsharded orbit diagram: status")
check("w1 peaks" in o, f"the terminal table has the peaks' column: {o!r}")
shards(OD, 2, "od")
rc, o, err = ev(f"merge {path('od1.json')} {path('od2.json')} to {path('odm.json')}; "
                f"merge {path('od1.json')} {path('od2.json')} to {path('odm.csv')}; plot sweep to {path('odm.svg')}")
eq((rc, err), (0, ""), "merge of the orbit diagram: status")
eq(read("odm.json"), read("od.json"), "the merged orbit diagram's JSON is the unsharded one's")
eq(read("odm.csv"), read("od.csv"), "the merged orbit diagram's CSV is the unsharded one's")
eq(read("odm.svg"), read("od.svg"), "plot sweep of the merged orbit diagram = of the unsharded one")
J = json.loads(read("od.json"))
eq((J["transient"]["peaks"], J["transient"]["returns"]), ("w1", 6), "the JSON names the peaks' series and K")
pk = [q["peaks"] for q in J["points"]]
check(all(1 <= len(v) <= 6 for v in pk) and len(pk[2]) == 6, f"up to 6 maxima a point: {pk}")
check(abs(pk[2][0] - pk[2][2]) < 1e-4 and abs(pk[2][1] - pk[2][3]) < 1e-4 and abs(pk[2][0] - pk[2][1]) > 0.5,
      f"15300 Nm: the cycle's two maxima repeat: {pk[2]}")
head = read("od.csv").decode().splitlines()[0].split(",")
eq(head[-6:], [f"w1_peak{k} [rad/s]" for k in range(1, 7)], "the CSV's last 6 columns are the maxima")
row = read("od.csv").decode().splitlines()[3].split(",")
eq([float(x) for x in row[-6:]], pk[2], "the CSV's maxima are the JSON's")

# ---- a map: 4 x 3 points in 5 shards, under changed parameters
MAP = "sweep M0 14000 17000 4 Km -12000 -8000 3"
PRE = "set Q 80000 tau0 0.11; "
rc, o, err = ev(f"{PRE}{MAP} to {path('wmap.json')}; {MAP} to {path('wmap.csv')}")
eq((rc, err), (0, ""), "the unsharded map: status")
shards(MAP, 5, "map", PRE)
rc, out, err = ev(f"merge {path('map?.json')} to {path('mm.json')}; merge {path('map?.json')} to {path('mm.csv')}; "
                  f"plot map to {path('mm.svg')}")
eq((rc, err), (0, ""), "merge of the map, plot map: status")
eq(read("mm.json"), read("wmap.json"), "the merged map's JSON is the unsharded map's, byte for byte")
eq(read("mm.csv"), read("wmap.csv"), "the merged map's CSV is the unsharded map's, byte for byte")
rc, o, err = ev(f"{PRE}{MAP}; plot map to {path('wmap.svg')}")
eq(read("mm.svg"), read("wmap.svg"), "plot map of the merged map = of the unsharded one (SVG bytes)")
rc, o, err = ev(f"merge {path('map?.json')}; report {path('rep')}")
eq((rc, err), (0, ""), "report after merge: status")
check(os.path.exists(path("rep.md")), "report after merge writes its file")

# the JSON of a whole map merges too (loads it back)
rc, o, err = ev(f"merge {path('wmap.json')} to {path('again.json')}")
eq((rc, err, read("again.json")), (0, "", read("wmap.json")), "merge of a whole map's JSON gives it back")

# save replays the merge (not hours of sweep)
rc, o, err = ev(f"merge {path('map?.json')}; save {path('s.ss')}")
with open(path("s.ss")) as f:
    saved = f.read()
check(f"merge {path('map?.json')}" in saved, f"save keeps the merge: {saved!r}")
rc, o, err = ev(f"load {path('s.ss')}; plot map to {path('ms.svg')}")
eq((rc, err), (0, ""), "the saved session replays")
eq(read("ms.svg"), read("wmap.svg"), "the replayed merge draws the same map")

# ---- refusals (the sweep's shards p1..p4)
p = P


def refused(args, want, what):
    rc, out, err = ev("merge " + args)
    eq((rc, first_line(err)), (1, "-e:1: merge: " + want), what)
    return out


# a missing shard: named, with the command that computes only it
out = refused(f"{p[0]} {p[1]} {p[3]}", "1 of 4 shards missing or incomplete (listed above): nothing merged",
              "missing shard 3")
check("shard 3/4 (points 3 .. 4) is missing" in out, f"the missing shard is named: {out!r}")
lines = [l.strip() for l in out.splitlines() if l.strip().startswith("stickslip ")]
eq(len(lines), 1, f"one command computes the missing shard: {out!r}")
if lines:
    words = shlex.split(lines[0])
    eq(words, ["stickslip", "-e", f"{SW} shard 3/4 to {path('p3.json')}"], "the command for shard 3")
    os.remove(p[2])
    rc, o, err = run(*words[1:])
    eq((rc, err), (0, ""), "the command of the message computes shard 3")
    rc, o, err = ev(f"merge {path('p*.json')} to {path('m2.json')}")
    eq((rc, err, read("m2.json")), (0, "", read("whole.json")), "and the merge is whole again")
# the map's missing shards carry the parameters in the command
rc, out, err = ev(f"merge {path('map1.json')} {path('map2.json')} {path('map5.json')}")
check(rc == 1 and f"stickslip -e 'set Q 80000 tau0 0.11' -e '{MAP} shard 3/5 to {path('map3.json')}'" in out,
      f"the map's missing shards: the command sets the parameters first: {out!r}")
check("shard 4/5 (points 7 .. 8) is missing" in out, f"every missing shard is named: {out!r}")

refused(f"{p[0]} {p[1]} {p[1]} {p[2]} {p[3]}", f"shard 2/4 given twice: {p[1]} and {p[1]}", "duplicate")
with open(p[1], "rb") as f, open(path("copy2.json"), "wb") as g:
    g.write(f.read())
refused(f"{p[0]} {p[1]} {path('copy2.json')} {p[2]} {p[3]}",
        f"shard 2/4 given twice: {p[1]} and {path('copy2.json')}", "duplicate under another name")
rc, o, err = ev(f"set Q 80000; {SW} shard 3/4 to {path('q3.json')}")
refused(f"{p[0]} {p[1]} {path('q3.json')} {p[3]}",
        f"{path('q3.json')} has a different parameter set: Q = 80000 against 82000 in {p[0]}",
        "different parameters")
SW2 = SW.replace("settle 0.1", "settle 0.2")
rc, o, err = ev(f"{SW2} shard 3/4 to {path('c3.json')}")
refused(f"{p[0]} {p[1]} {path('c3.json')} {p[3]}",
        f"{path('c3.json')} is a shard of another command: '{SW2}' against '{SW}' in {p[0]}",
        "different command")
rc, o, err = ev(f"{SW} shard 3/5 to {path('n3.json')}")
refused(f"{p[0]} {p[1]} {path('n3.json')} {p[3]}", f"{path('n3.json')} is shard 3 of 5, {p[0]} is of 4",
        "different number of shards")


def edited(src, dst, fn):
    with open(src) as f:
        d = json.load(f)
    fn(d)
    with open(dst, "w") as f:
        json.dump(d, f)


edited(p[2], path("b3.json"), lambda d: d.update(build="stickslip 0.0.9 (git 0123abc, gcc 1.0)"))
refused(f"{p[0]} {p[1]} {path('b3.json')} {p[3]}",
        f"{path('b3.json')} was computed by another build: 'stickslip 0.0.9 (git 0123abc, gcc 1.0)' "
        f"against '{json.loads(read('p1.json'))['build']}' in {p[0]}", "different build")
edited(p[2], path("i3.json"), lambda d: d.update(partial=True, done=1))
out = refused(f"{p[0]} {p[1]} {path('i3.json')} {p[3]}",
              "1 of 4 shards missing or incomplete (listed above): nothing merged", "interrupted shard")
check(f"shard 3/4 ({path('i3.json')}, points 3 .. 4) is partial: 1 of 2 points computed" in out,
      f"the interrupted shard is named: {out!r}")
check(f"-e '{SW} shard 3/4 to {path('i3.json')}'" in out, f"with the command that recomputes it: {out!r}")
edited(p[2], path("old3.json"), lambda d: [d.pop(k) for k in ("command", "build", "params")])
refused(f"{p[0]} {p[1]} {path('old3.json')} {p[3]}",
        f"{path('old3.json')} has no command, build or parameters in it (written by an older stickslip): "
        "compute the shard again", "a shard without the metadata")
rc, o, err = ev(f"{SW} shard 1/4 to {path('c1.csv')}")
refused(f"{path('c1.csv')} {p[1]}",
        f"{path('c1.csv')}: a CSV shard does not carry the command, the parameters and the build that merge "
        "checks; write the shards with to FILE.json (their CSV parts join with cat)", "a CSV shard")
with open(path("bad.json"), "w") as f:
    f.write('{"param1": {"name": "M0",\n "n": 3,, }')
refused(path("bad.json"), f"{path('bad.json')} is not valid JSON (line 2: expected a key): "
        "expected the JSON of a sweep ... to FILE.json", "not JSON")
with open(path("other.json"), "w") as f:
    f.write('{"states": []}')
refused(path("other.json"), f"{path('other.json')} is not the JSON of a sweep (sweep ... to FILE.json)",
        "JSON of something else")
refused(path("nothing*.json"), f"no file matches '{path('nothing*.json')}'", "a pattern without files")
refused("/dev/zero", "cannot read '/dev/zero': not a regular file", "a device")
refused(TMP, f"cannot read '{TMP}': it is a directory", "a directory")
refused(path("absent.json"), f"cannot read '{path('absent.json')}': No such file or directory", "no file")
refused(f"{p[0]} to x.txt", "to 'x.txt': unknown extension '.txt'; accepted .csv and .json", "bad output")
refused("to x.json", "no shard files, only 'to FILE'; usage: merge SHARD.json... [to FILE.csv|FILE.json]",
        "merge with only to FILE")
rc, o, err = ev("merge")
eq(rc, 1, "merge without files: status")
check("missing" in first_line(err) and "usage: merge" in err, f"merge without files: {err!r}")
# a refusal leaves the session as it was: no sweep to draw
rc, o, err = ev(f"merge {p[0]} {p[1]}; plot sweep to {path('none.svg')}", "--keep-going")
check("no sweep yet" in err and not os.path.exists(path("none.svg")),
      f"after a refused merge there is still no sweep: {err!r}")
done("test_merge")
