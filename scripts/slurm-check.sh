#!/usr/bin/env bash
# A real scheduler run of `shadetree farm slurm`: installs Slurm from Debian's packages
# (slurm-wlm, munge), starts a one-node cluster on this machine (munged, slurmctld and slurmd on
# localhost), submits the generated array job for a 12-frame sequence in 4 chunks, waits for
# it, and checks every frame equals a single-process render byte for byte. Stops the daemons
# it started at the end, whatever happens.
#
# Needs root (it installs packages and runs the daemons). With --optional (as .ci/run calls
# it) a machine where Slurm cannot be installed or started is skipped with a message and exit
# 0; a job that runs and renders wrong frames fails either way.
#
#   bash scripts/slurm-check.sh                # builds target/release/shadetree if missing
#   SHADETREE=path/to/shadetree bash scripts/slurm-check.sh [--optional]
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${SHADETREE:-$ROOT/target/release/shadetree}
TIMEOUT=${SLURM_CHECK_TIMEOUT:-600}
OPTIONAL=0
[ "${1:-}" = "--optional" ] && OPTIONAL=1
T0=$(date +%s)

# The machine cannot run the check: skipped under --optional, a failure otherwise.
unavailable() {
    if [ "$OPTIONAL" = 1 ]; then
        echo "slurm-check: skipped: $1"
        exit 0
    fi
    echo "FAIL: $1"
    exit 1
}

elapsed() {
    echo "$(($(date +%s) - $1)) s"
}

[ "$(id -u)" = 0 ] || unavailable "needs root to install and run slurmctld, slurmd and munged"

if [ ! -x "$BIN" ]; then
    echo "== building $BIN"
    (cd "$ROOT" && cargo build --release)
fi
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    echo "== installing slurm-wlm and munge"
    t=$(date +%s)
    command -v apt-get >/dev/null || unavailable "no apt-get to install slurm-wlm and munge"
    if ! { apt-get update -qq &&
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null; }; then
        unavailable "apt-get could not install slurm-wlm and munge"
    fi
    echo "== installed in $(elapsed "$t")"
fi
echo "== $(slurmctld -V), $(munged -V 2>&1 | head -1)"

WORK=$(mktemp -d /tmp/shadetree-slurm.XXXXXX)
chmod 755 "$WORK"
PIDS=()
PASSED=0
cleanup() {
    echo "== stopping the daemons"
    for p in "${PIDS[@]}"; do
        kill "$p" 2>/dev/null || true
    done
    for f in "$WORK/slurmd.pid" "$WORK/slurmctld.pid" "$WORK/munged.pid"; do
        [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null || true
    done
    sleep 1
    if [ "$PASSED" = 1 ]; then
        rm -rf "$WORK"
    else
        echo "== logs and frames kept in $WORK"
    fi
}
trap cleanup EXIT

# --- munge: a fresh key and socket of our own, so a system munged is left alone ------------
MUNGE_SOCKET=$WORK/munge/munge.socket
mkdir -p "$WORK/munge"
dd if=/dev/urandom of="$WORK/munge/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$WORK/munge"
chmod 755 "$WORK/munge"
chmod 400 "$WORK/munge/munge.key"
runuser -u munge -- munged --key-file="$WORK/munge/munge.key" --socket="$MUNGE_SOCKET" \
    --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge/munged.log" \
    --seed-file="$WORK/munge/munged.seed" ||
    unavailable "munged did not start (see $WORK/munge/munged.log)"
cp "$WORK/munge/munged.pid" "$WORK/munged.pid"

# --- slurm: one node, this machine -----------------------------------------------------------
HOST=$(hostname -s)
CPUS=$(nproc)
export SLURM_CONF=$WORK/slurm.conf
mkdir -p "$WORK/state" "$WORK/spool"
cat >"$SLURM_CONF" <<EOF
ClusterName=shadetree
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MinJobAge=3600
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=check Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
t=$(date +%s)
slurmctld -i || unavailable "slurmctld did not start (see $WORK/slurmctld.log)"
slurmd || unavailable "slurmd did not start (see $WORK/slurmd.log)"
up=0
for _ in $(seq 60); do
    if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
        up=1
        break
    fi
    sleep 1
done
if [ "$up" = 0 ]; then
    tail -5 "$WORK/slurmctld.log" "$WORK/slurmd.log" 2>/dev/null || true
    unavailable "the one-node cluster did not come up in 60 s"
fi
echo "== cluster up in $(elapsed "$t"):"
sinfo

# --- the sequence: a recipe whose light and ball move over 12 frames -------------------------
cd "$WORK"
# The project file makes this folder the root of the files below it, so `farm status` on
# farm/ may compare the scene and graph the render read here.
: >shadetree.toml
cp "$ROOT/graphs/toon.shade" toon.shade
cat >scene.toml <<'EOF'
width = 64
height = 48
spp = 4
background = [0.9, 0.9, 0.85]

[shading]
graph = "toon.shade"

[[object]]
name = "ground"
shape = "plane"
size = [6.0]

[[object]]
name = "ball"
shape = "sphere"
radius = 0.5
translate = [0.0, 0.5, 0.0]

[[light]]
name = "sun"
type = "directional"
direction = [-1.0, -2.0, -1.0]

[camera]
position = [0.0, 2.0, 4.0]
look_at = [0.0, 0.4, 0.0]
fov = 40

[animation]
frames = [0, 11]
fps = 12

[[animate]]
target = "light.sun.direction"
keys = [[0, [-1.0, -2.0, -1.0]], [11, [1.0, -1.0, -0.5]]]

[[animate]]
target = "object.ball.translate"
keys = [[0, [0.0, 0.5, 0.0]], [11, [0.8, 0.5, 0.4]]]
EOF
mkdir -p ref farm
echo "== single-process reference render"
"$BIN" render scene.toml --frames 0..11 -o 'ref/f####.png' --quiet
"$BIN" farm slurm scene.toml --frames 0..11 --chunks 4 -o 'farm/f####.png' --partition check >job.sh
echo "== job.sh:"
cat job.sh
# Submits job.sh and waits for every task; prints the task logs.
run_job() {
    local job start states
    job=$(sbatch --parsable job.sh)
    JOB=$job
    echo "== submitted array job $job"
    start=$(date +%s)
    while [ -n "$(squeue -h -j "$job" 2>/dev/null)" ]; do
        if [ $(($(date +%s) - start)) -gt "$TIMEOUT" ]; then
            echo "FAIL: the job did not finish in $TIMEOUT s"
            squeue -j "$job" || true
            tail -20 "$WORK/slurmctld.log" "$WORK/slurmd.log" || true
            exit 1
        fi
        sleep 1
    done
    echo "== finished after $(elapsed "$start"); task states:"
    states=$(scontrol -o show job "$job" | grep -o 'ArrayTaskId=[0-9]* .*JobState=[A-Z]*' |
        sed -E 's/ArrayTaskId=([0-9]+) .*JobState=([A-Z]+)/task \1 \2/' | sort)
    echo "$states"
    if [ "$(echo "$states" | grep -c COMPLETED)" -ne 4 ]; then
        echo "FAIL: not every task completed"
        cat farm/shadetree-scene-"$job"_*.log 2>/dev/null || true
        exit 1
    fi
    echo "== task logs:"
    # `farm slurm` sends each task's log beside the frames (#SBATCH --output).
    for f in farm/shadetree-scene-"$job"_*.log; do
        echo "-- $f"
        cat "$f"
    done
}

run_job
echo "== comparing with the single-process render"
for i in $(seq 0 11); do
    f=$(printf 'f%04d.png' "$i")
    cmp "ref/$f" "farm/$f"
done
echo "12 of 12 frames byte-identical"
"$BIN" farm status 'farm/f####.png'

# --- a resubmission renders only what is missing -----------------------------------------
echo "== deleting farm/f0004.png and submitting the same job again"
rm farm/f0004.png
run_job
for task in 1 2 3 4; do
    want='skip-existing: 3 of 3 frames finished, rendering 0'
    [ "$task" = 2 ] && want='skip-existing: 2 of 3 frames finished, rendering 1'
    if ! grep -qF "$want" "farm/shadetree-scene-${JOB}_$task.log"; then
        echo "FAIL: task $task of the resubmission did not print: $want"
        exit 1
    fi
done
cmp ref/f0004.png farm/f0004.png
echo "frame 4 rendered again, byte-identical; the other tasks rendered nothing"
"$BIN" farm status 'farm/f####.png' | tail -1
PASSED=1
echo "PASS: slurm-check in $(elapsed "$T0")"
