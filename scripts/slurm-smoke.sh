#!/usr/bin/env bash
# Runs the Slurm recipe of docs/metrics.md ("Beyond one machine") for real: a one-node
# Slurm cluster on this machine (munged, slurmctld, slurmd, all in a temporary folder,
# /etc/slurm untouched), the suite as a job array of 4 shards, the merge as a job that
# depends on the array, and the merged results compared with a single-machine run on
# every non-timing metric.
#
#   scripts/slurm-smoke.sh [MUBENCH [SUITE]]     # default build/release/mubench, quick
#
# Installs Debian's slurm-wlm, munge and jq when missing (needs root). Exit 0: equal;
# 1: a failure; 77: skipped, with the reason (no root to install, the daemons cannot
# start here). MUBENCH_SMOKE_KEEP=1 keeps the temporary folder; SMOKE_TIMEOUT (s,
# default 300) bounds the wait for the jobs.
set -euo pipefail
SMOKE_NAME=slurm-smoke
. "$(dirname "$0")/smoke-common.sh"

smoke_args "$@"  # MB, SUITE
TIMEOUT=${SMOKE_TIMEOUT:-300}
SHARDS=4
start=$SECONDS

# slurmd starts each job as its user: root only (sudo is not enough for the daemons).
[ "$(id -u)" -eq 0 ] || smoke_skip "not root: slurmd and slurmctld run as root here"
smoke_install munge slurm-wlm jq
for c in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$c" >/dev/null || smoke_skip "$c not found after installing munge and slurm-wlm"
done

T=$(mktemp -d /tmp/mubench-slurm.XXXXXX)
chmod 0755 "$T"  # the state and spool folders are read by the daemons, all root here
PIDS=()
array="" merge=""
# Our slurmstepd processes, by pid: slurmstepd runs in a session of its own, so it is
# found by its environment, which carries our SLURM_CONF (slurmd passes it on).
our_steps() {
  local p
  for p in $(pgrep -x slurmstepd || true); do
    tr '\0' '\n' 2>/dev/null </proc/"$p"/environ | grep -qx "SLURM_CONF=$T/slurm.conf" && echo "$p"
  done
  return 0
}
cleanup() {
  local rc=$? p left
  # Jobs still running (an interrupt, a timeout) are cancelled while the daemons still
  # run, so that each slurmstepd can report the end and exit.
  if [ -n "$array$merge" ]; then
    scancel ${array:+"$array"} ${merge:+"$merge"} 2>/dev/null || true
    for _ in $(seq 100); do [ -z "$(squeue -h -o %i 2>/dev/null)$(our_steps)" ] && break; sleep 0.1; done
  fi
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
    wait "$p" 2>/dev/null || true
  done
  left=$(our_steps | xargs)
  if [ -n "$left" ]; then
    smoke_log "ending left-over slurmstepd: $left"
    # shellcheck disable=SC2086
    kill -9 $left 2>/dev/null || true
  fi
  if [ "${MUBENCH_SMOKE_KEEP:-0}" = 1 ]; then smoke_log "kept $T"; else rm -rf "$T"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

show_logs() {
  local f
  for f in "$T"/munged.log "$T"/slurmctld.log "$T"/slurmd.log "$T"/out/slurm-*.out; do
    [ -s "$f" ] && { echo "---- $f (last 30 lines)"; tail -n 30 "$f"; } >&2
  done
  return 0
}

# munge: our own key, socket and daemon, so a system munged (if any) is left alone. The
# daemons run in sessions of their own (setsid, which execs: $! is the daemon): a Ctrl-C
# or a timeout's signal to the process group reaches this script only, whose trap then
# cancels the jobs and stops the daemons in order (slurmstepd outlives a dead slurmd).
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/out"
chmod 0755 "$T/munge"
mungekey --create --keyfile="$T/munge/munge.key" 2>"$T/mungekey.log" ||
  dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 0400 "$T/munge/munge.key"
MSOCK="$T/munge/munge.socket"
setsid munged --foreground --key-file="$T/munge/munge.key" --socket="$MSOCK" \
  --pid-file="$T/munge/munged.pid" --seed-file="$T/munge/munged.seed" --log-file="$T/munged.log" \
  >>"$T/munged.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$MSOCK" ] && break; sleep 0.1; done
[ -S "$MSOCK" ] || { show_logs; smoke_skip "munged did not start"; }
echo ok | munge --socket="$MSOCK" | unmunge --socket="$MSOCK" >/dev/null 2>&1 ||
  { show_logs; smoke_skip "munge cannot encode and decode a credential here"; }

# slurm.conf: one node, no cgroups (proctrack/linuxproc, task/none), no accounting,
# ports off the default ones so that a real Slurm on this host is not disturbed.
HOST=$(hostname -s)
CPUS=$(nproc)
export SLURM_CONF="$T/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=mubench-smoke
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MSOCK
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=256 State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

setsid slurmctld -D -c -i >>"$T/slurmctld.log" 2>&1 &
PIDS+=($!)
setsid slurmd -D -N "$HOST" >>"$T/slurmd.log" 2>&1 &
PIDS+=($!)
state=""
for _ in $(seq 120); do
  state=$(sinfo -h -n "$HOST" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null || { show_logs; smoke_skip "a daemon exited at start (see its log above)"; }; done
  sleep 0.5
done
[ "$state" = idle ] || { sinfo -N -l >&2 || true; show_logs; smoke_skip "the node is not idle after 60 s (state '${state:-none}')"; }
smoke_log "one-node Slurm up (node $HOST, $CPUS CPUs) after $((SECONDS - start)) s"

# The recipe of docs/metrics.md, with 4 shards of one CPU each.
cat >"$T/shards.sbatch" <<EOF
#!/bin/bash
#SBATCH --array=0-$((SHARDS - 1))
#SBATCH --cpus-per-task=1
#SBATCH --output=$T/out/slurm-%A_%a.out
echo "mubench-smoke: task \$SLURM_ARRAY_TASK_ID of job \$SLURM_ARRAY_JOB_ID on \$(hostname)"
"$MB" run --suite "$SUITE" --jobs 1 --shard \${SLURM_ARRAY_TASK_ID}/$SHARDS --out "$T/runs/shard-\${SLURM_ARRAY_TASK_ID}" >/dev/null
EOF
cd "$T"
array=$(sbatch --parsable "$T/shards.sbatch") || { show_logs; smoke_fail "sbatch of the array failed"; }
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterok:"$array" --output="$T/out/slurm-merge.out" \
  --wrap "\"$MB\" merge \"$T\"/runs/shard-* --out \"$T/merged\"") || { show_logs; smoke_fail "sbatch of the merge failed"; }
merge=${merge%%;*}
smoke_log "submitted array job $array (${SHARDS} shards) and merge job $merge (afterok)"

# The single-machine reference, while Slurm runs the shards.
smoke_single "$MB" "$SUITE" "$T/single"

# How many array tasks reached their first line (a batch script that slurmd launched).
tasks_started() { cat "$T"/out/slurm-"${array}"_*.out 2>/dev/null | grep -c '^mubench-smoke: task' || true; }
deadline=$((SECONDS + TIMEOUT))
while [ -n "$(squeue -h -j "$array,$merge" -o %i 2>/dev/null)" ]; do
  if [ $SECONDS -ge $deadline ]; then
    squeue -l >&2 || true; show_logs
    smoke_fail "jobs still queued or running after $TIMEOUT s"
  fi
  for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null || { show_logs; smoke_fail "a daemon died while the jobs ran (see its log above)"; }; done
  reasons=$(squeue -h -j "$array,$merge" -o %r 2>/dev/null || true)
  if grep -qi 'launch failed' <<<"$reasons" || { grep -q DependencyNeverSatisfied <<<"$reasons" && [ "$(tasks_started)" -eq 0 ]; }; then
    scontrol show job "$array" >&2 || true; show_logs
    smoke_skip "slurmd could not launch the jobs here (see the logs above)"
  fi
  if grep -q DependencyNeverSatisfied <<<"$reasons"; then
    scontrol show job "$array" >&2 || true; show_logs
    smoke_fail "a shard failed, the merge job will never run"
  fi
  sleep 1
done

# Finished jobs stay in slurmctld for MinJobAge: every task must be COMPLETED, exit 0.
states=$(scontrol -o show job "$array" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | xargs || true)
mstate=$(scontrol -o show job "$merge" 2>/dev/null | grep -o 'JobState=[A-Z_]*' || true)
smoke_log "array tasks: $states; merge: $mstate"
if [ "$(tasks_started)" -eq 0 ]; then
  show_logs; smoke_skip "slurmd launched none of the array tasks here"
fi
[ "$states" = "$SHARDS JobState=COMPLETED" ] && [ "$mstate" = JobState=COMPLETED ] ||
  { scontrol show job "$array" >&2 || true; show_logs; smoke_fail "not every job completed"; }
grep -h '^mubench-smoke: task' "$T"/out/slurm-"${array}"_*.out >&2

smoke_compare "$T/single/results.json" "$T/merged/results.json" "$T"
smoke_log "PASS in $((SECONDS - start)) s"
