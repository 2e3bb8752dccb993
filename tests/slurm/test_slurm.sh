#!/usr/bin/env bash
# A map in 4 shards on a real single-node Slurm, through scripts/slurm-sweep:
# starts munged, slurmctld and slurmd (Debian's munge and slurm-wlm) as root
# in a temporary directory (its own slurm.conf, munge key, sockets, ports and
# spool; one node of 2 CPUs; no systemd, no cgroups), submits the map as an
# array job with the dependent merge job, waits, and checks that the merged
# CSV and JSON equal the unsharded map's byte for byte.  The daemons are
# stopped and the directory removed on exit, also on failure.  Where Slurm
# cannot be started the test fails with the reason; it never skips.
#   tests/slurm/test_slurm.sh [STICKSLIP]     (default build/stickslip)
# Prints "slurm: ok" or "slurm: FAIL: reason"; exit status 0 or 1.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
exe=$(realpath -m "${1:-$here/build/stickslip}")
t0=$SECONDS
fail() { echo "slurm: FAIL: $*"; exit 1; }
say() { echo "slurm: $*"; }

[ -x "$exe" ] || fail "no program at $exe (build it first: bash scripts/setup build)"
[ "$(id -u)" -eq 0 ] ||
  fail "needs root to start munged, slurmctld and slurmd (run bash scripts/test as root, as CI does)"
for t in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$t" >/dev/null ||
    fail "$t is not installed (packages munge, slurmctld, slurmd, slurm-client: scripts/debian-packages-slurm.txt)"
done

# /tmp is world-writable: munged refuses sockets and keys under it, so the
# directory is made under /var/tmp with root-only parents checked by munged.
dir=$(mktemp -d /var/tmp/stickslip-slurm-XXXXXX) || fail "cannot make a temporary directory"
chmod 755 "$dir"
pids=()
stop() {
  local p i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    p=${pids[i]}
    kill "$p" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  rm -rf "$dir"
}
trap stop EXIT
trap 'exit 130' INT TERM
show_logs() { # the daemons' last lines, for a failure
  local f
  for f in "$dir"/log/*.log; do
    [ -s "$f" ] || continue
    echo "---- $(basename "$f") (last 15 lines)"
    tail -15 "$f"
  done
}

mkdir -p "$dir/log" "$dir/state" "$dir/spool/ssnode" "$dir/munge" "$dir/key" "$dir/run" "$dir/work"
chmod 700 "$dir/key" # the key private, the socket's directory open to all (munged checks both)
# free TCP ports for slurmctld and slurmd (another Slurm may be running)
read -r pctl pd < <(python3 -c '
import socket
ss = [socket.socket() for _ in range(2)]
for s in ss: s.bind(("127.0.0.1", 0))
print(*[s.getsockname()[1] for s in ss])') || fail "cannot find free ports"

mungekey -c -k "$dir/key/munge.key" >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$dir/key/munge.key" bs=1024 count=1 status=none
chmod 400 "$dir/key/munge.key"
sock=$dir/munge/munge.socket
munged --force --socket="$sock" --key-file="$dir/key/munge.key" \
  --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" \
  --seed-file="$dir/key/munged.seed" >"$dir/log/munged.out" 2>&1 ||
  { cat "$dir/log/munged.out"; show_logs; fail "munged did not start (above)"; }
pids+=("$(cat "$dir/run/munged.pid")")

host=$(hostname -s)
cpus=2
cat >"$dir/slurm.conf" <<EOF
ClusterName=stickslip-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$pctl
SlurmdPort=$pd
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
ReturnToService=2
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=ssnode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=ssnode Default=YES MaxTime=INFINITE State=UP
EOF
# slurmd loads a cgroup plugin at start whatever the other plugins are, and
# its default (autodetect) fails where no cgroup file system is mounted (a
# chroot, a container): "Unable to initialize cgroup plugin".  Nothing here
# uses cgroups (proctrack/linuxproc, task/none, jobacct_gather/none), so:
# Slurm 23.11 and later are told CgroupPlugin=disabled; 22.05 (Debian 12)
# knows no "disabled" but its cgroup/v1 plugin starts without any mount
# (checked with /sys/fs/cgroup unmounted, empty, and cgroup2 only) and is
# only asked for cgroups by the plugins this configuration does not load.
version=$(slurmd -V | sed -n 's/^slurm[^ ]* \([0-9]*\)\.\([0-9]*\).*/\1 \2/p')
read -r vmaj vmin <<<"${version:-0 0}"
if [ "$vmaj" -gt 23 ] || { [ "$vmaj" -eq 23 ] && [ "$vmin" -ge 11 ]; }; then
  echo "CgroupPlugin=disabled" >"$dir/cgroup.conf"
else
  echo "CgroupPlugin=cgroup/v1" >"$dir/cgroup.conf"
fi
export SLURM_CONF=$dir/slurm.conf
unset SLURM_JOB_ID SLURM_ARRAY_TASK_ID

slurmctld -c -f "$SLURM_CONF" >"$dir/log/slurmctld.out" 2>&1 ||
  { cat "$dir/log/slurmctld.out"; show_logs; fail "slurmctld did not start (above)"; }
for _ in $(seq 50); do [ -s "$dir/run/slurmctld.pid" ] && break; sleep 0.1; done
[ -s "$dir/run/slurmctld.pid" ] || { show_logs; fail "slurmctld wrote no pid file"; }
pids+=("$(cat "$dir/run/slurmctld.pid")")
slurmd -f "$SLURM_CONF" -N ssnode >"$dir/log/slurmd.out" 2>&1 || {
  cat "$dir/log/slurmd.out"; show_logs
  if grep -qs "cgroup plugin" "$dir/log/slurmd.log" "$dir/log/slurmd.out"; then
    fail "slurmd $vmaj.$vmin could not start its cgroup plugin with $(cat "$dir/cgroup.conf") (above;" \
      "/sys/fs/cgroup: $(stat -f -c %T /sys/fs/cgroup 2>/dev/null || echo absent)): this Slurm needs" \
      "a cgroup file system that this machine (a chroot or container?) does not give it"
  fi
  fail "slurmd did not start (above)"
}
for _ in $(seq 50); do [ -s "$dir/run/slurmd.pid" ] && break; sleep 0.1; done
[ -s "$dir/run/slurmd.pid" ] || { show_logs; fail "slurmd wrote no pid file"; }
pids+=("$(cat "$dir/run/slurmd.pid")")

# the node must come up idle
state=
for _ in $(seq 100); do
  state=$(sinfo -h -N -n ssnode -o %t 2>/dev/null | head -1)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { sinfo -N -l 2>&1; show_logs; fail "the node did not become idle (state '${state:-none}')"; }
say "single-node Slurm up in $((SECONDS - t0)) s ($(slurmctld -V), node ssnode, $cpus CPUs)"

# the unsharded map, here; then the same map as 4 tasks of an array job
cmd='sweep M0 14000 17000 4 Km -12000 -8000 3 transient 0.2 settle 0.1'
cd "$dir/work" || fail "no work directory"
"$exe" -q -e "$cmd to whole.json" -e "$cmd to whole.csv" >/dev/null 2>"$dir/log/whole.err" ||
  { cat "$dir/log/whole.err"; fail "the unsharded map failed (above)"; }
ts=$SECONDS
out=$(bash "$here/scripts/slurm-sweep" --exe "$exe" --dir "$dir/work/run" --wait \
        --time 10 --out merged.json 4 "$cmd" 2>&1)
rc=$?
echo "$out" | sed 's/^/  | /'
[ "$rc" -eq 0 ] || { show_logs; fail "slurm-sweep failed with status $rc (above)"; }
n_json=$(ls "$dir"/work/run/shard-*.json 2>/dev/null | wc -l)
[ "$n_json" -eq 4 ] || fail "$n_json shard files, expected 4"
cmp -s "$dir/work/run/merged.json" whole.json ||
  fail "the merged JSON differs from the unsharded map's"
# the same shards merged to CSV by the program itself
"$exe" -q -e "merge $dir/work/run/shard-*.json to merged.csv" >/dev/null 2>&1 ||
  fail "merge to CSV failed"
cmp -s merged.csv whole.csv || fail "the merged CSV differs from the unsharded map's"
say "ok: 4 array tasks and the merge job in $((SECONDS - ts)) s; merged CSV and JSON equal the unsharded map byte for byte"

# a failed task is named, with the command that resubmits only it
rm -f "$dir/work/run/shard-3.json"
out=$(bash "$dir/work/run/merge.sh" 2>&1)
rc=$?
echo "$out" | sed 's/^/  | /'
[ "$rc" -ne 0 ] || fail "the merge job succeeded without shard 3"
line=$(echo "$out" | grep -- "--array=3 " | sed 's/^ *//') ||
  fail "the merge job did not name the sbatch line for task 3"
# that line, run (the merge waited for), recomputes task 3 alone and merges
rm -f "$dir/work/run/merged.json"
eval "${line/sbatch --dependency/sbatch --wait --dependency}" >/dev/null ||
  { cat "$dir/work/run/logs/merge.out"; fail "the line that recomputes task 3 failed: $line"; }
cmp -s "$dir/work/run/merged.json" whole.json ||
  fail "after task 3 was recomputed, the merged JSON differs from the unsharded map's"
say "ok: without shard 3 the merge job names it; its sbatch line recomputes only task 3 and merges"
say "ok ($((SECONDS - t0)) s)"
