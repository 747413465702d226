#!/usr/bin/env bash
# A real Slurm run of the README's job-array recipe ("Building a large map on a cluster"):
# installs Slurm and munge from the distribution's packages (Debian-like, as root), starts a
# one-node cluster whose configuration, state and logs live in a scratch folder, submits
# `maps build --shard I/N` as a job array on configs/tiny.toml, waits, merges, and checks
# that the merged map equals a single-machine build of the same configuration bit for bit
# (every dataset; the attributes that differ are printed and must be build metadata only);
# then `dataset --shard I/N` as a second array on the merged map, `dataset merge`, and checks
# that the merged index lists every run of the spec once and that the index and every run
# file equal a single-machine `dataset` run of the same spec.
# Stops the daemons it started on exit, whatever happens.
#
# The job scripts are not written here: they are read from the README (between the
# `slurm-job` and `slurm-dataset-job` markers), so the README shows exactly what this test runs.
#
# Usage: scripts/slurm-smoke.sh   (from .ci/run after the test suite; needs root, apt-get,
# python3 with h5py; uses target/release/tribogear, or $TRIBOGEAR_BIN)
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)
T0=$(date +%s)
say() { echo "slurm-smoke [$(($(date +%s) - T0)) s]: $*"; }

BIN=${TRIBOGEAR_BIN:-$REPO/target/release/tribogear}
if [ ! -x "$BIN" ]; then
  cargo build --release --quiet
fi
CONFIG=$REPO/configs/tiny.toml

# -- packages ----------------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  say "installing slurm-wlm and munge"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

WORK=$(mktemp -d /tmp/tribogear-slurm.XXXXXX)
STARTED_MUNGE=""
stop_daemons() {
  local pidfile pid
  for pidfile in "$WORK/slurmd.pid" "$WORK/slurmctld.pid"; do
    if [ -s "$pidfile" ]; then
      pid=$(cat "$pidfile")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    fi
  done
  if [ -n "$STARTED_MUNGE" ] && [ -s /run/munge/munged.pid ]; then
    kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true
  fi
}
on_exit() {
  local rc=$?
  stop_daemons
  if [ "$rc" -ne 0 ]; then
    say "FAILED (exit $rc); logs in $WORK"
    tail -n 20 "$WORK"/*.log "$WORK"/job/logs/* 2>/dev/null || true
  else
    rm -rf "$WORK"
  fi
  exit "$rc"
}
trap on_exit EXIT

# -- munge (authentication) --------------------------------------------------------------
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  [ -f /etc/munge/munge.key ] || mungekey -c
  chown -R munge:munge /etc/munge
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  su -s /bin/sh munge -c munged
  STARTED_MUNGE=1
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge | grep -q 'STATUS: *Success' || { say "munge does not work"; exit 1; }

# -- a one-node cluster (configuration in the scratch folder, not /etc/slurm) -------------
HOST=$(hostname)
mkdir -p "$WORK/state" "$WORK/spool" "$WORK/job/logs" "$WORK/job/shards" "$WORK/job/maps"
export SLURM_CONF=$WORK/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=tribogear-smoke
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
NodeName=$HOST CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
say "starting slurmctld and slurmd on $HOST ($(nproc) CPUs)"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do
  sinfo -h -o '%t' 2>/dev/null | grep -qx idle && break
  sleep 0.2
done
sinfo -h -o '%t' | grep -qx idle || { say "the node did not become idle"; sinfo; exit 1; }

# -- the README's job script, submitted as a job array -----------------------------------
JOB=$WORK/job/maps-shards.sh
awk '/<!-- slurm-job -->/{on=1; next} /<!-- \/slurm-job -->/{on=0} on && !/^ *```/' \
  README.md >"$JOB"
grep -q 'maps build' "$JOB" || { say "no job script between the README's slurm-job markers"; exit 1; }
cd "$WORK/job"
export PATH=$(dirname "$BIN"):$PATH CONFIG
SHARDS=$(sed -n 's/^#SBATCH --array=1-\([0-9]*\)$/\1/p' "$JOB")
say "sbatch --wait (an array of $SHARDS tasks: maps build --shard I/$SHARDS)"
timeout 240 sbatch --wait "$JOB"
[ "$(ls shards/map.shard-*.h5 | wc -l)" -eq "$SHARDS" ] || { say "not $SHARDS shard files"; exit 1; }

# -- merge and compare with a single-machine build ---------------------------------------
tribogear maps merge shards/map.shard-*.h5 --out maps/merged.h5
tribogear maps build --config "$CONFIG" --out maps/single.h5 >/dev/null 2>&1
python3 - maps/merged.h5 maps/single.h5 <<'EOF'
import sys, h5py, numpy as np
merged, single = (h5py.File(p, "r") for p in sys.argv[1:3])
names = []
single.visititems(lambda n, o: names.append(n))
others = []
merged.visititems(lambda n, o: others.append(n))
assert sorted(names) == sorted(others), f"objects differ: {sorted(set(names) ^ set(others))}"
datasets = [n for n in names if isinstance(single[n], h5py.Dataset)]
for n in datasets:
    a, b = merged[n], single[n]
    assert a.dtype == b.dtype and a.shape == b.shape, n
    assert a[()].tobytes() == b[()].tobytes() and np.array_equal(a[()], b[()], equal_nan=True), n
differ = []
for n in ["/"] + names:
    for k in set(merged[n].attrs) | set(single[n].attrs):
        va, vb = merged[n].attrs.get(k), single[n].attrs.get(k)
        if va is None or vb is None or not np.array_equal(np.asarray(va), np.asarray(vb)):
            differ.append(f"{n}@{k}")
# a build's own timing is all that may differ
assert set(differ) <= {"/@created_unix_s", "/@build_wall_s"}, differ
print(f"merged == single build: {len(datasets)} datasets bit for bit; "
      f"attributes that differ: {', '.join(differ) or 'none'}")
EOF
# -- dataset --shard: the README's second job script as another array, merged, compared ----
DJOB=$WORK/job/dataset-shards.sh
awk '/<!-- slurm-dataset-job -->/{on=1; next} /<!-- \/slurm-dataset-job -->/{on=0} on && !/^ *```/' \
  "$REPO/README.md" >"$DJOB"
grep -q 'tribogear dataset' "$DJOB" || { say "no job script between the README's slurm-dataset-job markers"; exit 1; }
SPEC=$WORK/job/smoke-dataset.toml
cat >"$SPEC" <<EOF
# 2 models x 2 cracks x 3 windows x 2 noise seeds = 24 runs of 4 simulations
config = "$CONFIG"
maps = "maps/merged.h5"
[grid]
models = ["ddc", "hertz"]
cracks = [0.0, 0.7]
noise_seeds = [1, 2]
repeats = 3
[window]
revolutions = 1.0
[output]
sample_rate_hz = 20000.0
noise_snr_db = 30.0
EOF
DATASET=$WORK/job/dataset
export SPEC DATASET
DSHARDS=$(sed -n 's/^#SBATCH --array=1-\([0-9]*\)$/\1/p' "$DJOB")
say "sbatch --wait (an array of $DSHARDS tasks: dataset --shard I/$DSHARDS)"
timeout 240 sbatch --wait "$DJOB"
[ "$(ls "$DATASET"/index.shard-*-of-"$DSHARDS".csv | wc -l)" -eq "$DSHARDS" ] || { say "not $DSHARDS shard indexes"; exit 1; }
tribogear dataset merge "$DATASET"
tribogear dataset --spec "$SPEC" --out "$WORK/job/dataset-single" >/dev/null 2>&1
python3 - "$DATASET" "$WORK/job/dataset-single" <<'EOF'
import sys, json, os
merged, single = sys.argv[1:3]
rows = lambda d: [l for l in open(os.path.join(d, "index.csv")) if not l.startswith("#")]
m, s = rows(merged), rows(single)
runs = json.load(open(os.path.join(merged, "manifest.json")))["runs"]
assert len(m) == runs + 1, f"merged index: {len(m) - 1} rows, the grid {runs} runs"
assert m == s, "merged index rows differ from the single-machine run's"
numbers = sorted(int(l.split(",")[0]) for l in m[1:])
assert numbers == list(range(runs)), "every run exactly once"
for line in m[1:]:
    f = line.split(",")[1]
    a, b = (open(os.path.join(d, f), "rb").read() for d in (merged, single))
    assert a == b, f"{f} differs from the single-machine run's"
sims = len(set(l.split(",")[3] for l in m[1:]))
print(f"dataset: {runs} runs of {sims} simulations; merged index == single-machine index, "
      "every run file byte for byte")
EOF
say "ok"
