#!/usr/bin/env bash
# A one-node Slurm cluster (munged, slurmctld, slurmd) and a throw-away PostgreSQL server on this
# machine, and a 4-task job array over meshes/ through both kinds of store:
#   1. every task writes one PostgreSQL database at once;
#   2. every task writes its own SQLite store, and a dependent job merges them (submit.sh).
# Then the two are compared with each other and with the file list. Everything lives in one
# folder (default /tmp/reuleaux-slurm-smoke) and is stopped at the end.
#   bash scripts/slurm_smoke.sh [FOLDER]
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
work=$(realpath -m "${1:-/tmp/reuleaux-slurm-smoke}")
bash scripts/setup.sh --cluster
bash scripts/build.sh --target reuleaux >/dev/null
program="$root/build/bin/reuleaux"
[[ "$(id -u)" == 0 ]] || { echo "slurm_smoke: run as root (slurmd starts jobs as their users)" >&2; exit 2; }

rm -rf "$work"
mkdir -p "$work"/{state,spool,logs,out}
host=$(hostname -s)
stop_all() {
  [[ -f "$work/slurmd.pid" ]] && kill "$(cat "$work/slurmd.pid")" 2>/dev/null || true
  [[ -f "$work/slurmctld.pid" ]] && kill "$(cat "$work/slurmctld.pid")" 2>/dev/null || true
  [[ -f "$work/munged.pid" ]] && kill "$(cat "$work/munged.pid")" 2>/dev/null || true
  bash scripts/pg_throwaway.sh stop "$work/pg" 2>/dev/null || true
}
trap stop_all EXIT

# munge: its own key, socket and files in the folder (--force: root, and a socket under /tmp).
mungekey --create --keyfile="$work/munge.key" --force 2>/dev/null || dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge.key"
munged --force --key-file="$work/munge.key" --socket="$work/munge.socket" --pid-file="$work/munged.pid" \
  --log-file="$work/logs/munged.log" --seed-file="$work/munge.seed"

cat >"$work/slurm.conf" <<CONF
ClusterName=reuleaux-smoke
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=${SMOKE_CTLD_PORT:-16817}
SlurmdPort=${SMOKE_SLURMD_PORT:-16818}
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/logs/slurmctld.log
SlurmdLogFile=$work/logs/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=smoke Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo
pg=$(PG_THROWAWAY_PORT=${SMOKE_PG_PORT:-55433} bash scripts/pg_throwaway.sh start "$work/pg")
echo "PostgreSQL: $pg"

# Each task gets one core, so that the four tasks run at once on this 2-core machine … in turns.
echo "== 1. four tasks, one PostgreSQL database"
sbatch --wait --array=0-3 --cpus-per-task=1 --output="$work/out/pg-%A_%a.log" \
  --export=ALL,INPUT="$root/meshes",DB="$pg",REULEAUX="$program" scripts/slurm/reuleaux_array.sbatch
for f in "$work"/out/pg-*.log; do echo "-- $(basename "$f")"; tail -n 3 "$f"; done

echo "== 2. four tasks, one SQLite store each, merged by a dependent job"
(cd "$work/out" && REULEAUX="$program" bash "$root/scripts/slurm/submit.sh" "$root/meshes" "$work/results.sqlite" 4 --cpus-per-task=1)
for _ in $(seq 600); do
  [[ -z "$(squeue -h)" ]] && break
  sleep 1
done
cat "$work"/out/reuleaux-merge-*.log

echo "== comparison"
files=$(find "$root/meshes" -type f | grep -ciE '\.(off|obj|stl|ply|pcd|xyz|pwn|gltf|glb|3mf|dae|fbx)$')
pg_rows=$(psql "$pg" -At -c "select count(*) from results")
pg_distinct=$(psql "$pg" -At -c "select count(distinct file) from results")
sqlite_rows=$("$program" export "$work/results.sqlite" --jsonl | wc -l)
echo "files under meshes/: $files; PostgreSQL rows: $pg_rows ($pg_distinct distinct); merged SQLite rows: $sqlite_rows"
psql "$pg" -c "select host, count(*) as rows, sum(case when ok then 1 else 0 end) as ok from results group by host"
psql "$pg" -c "select class, count(*) from results group by class order by 2 desc"
"$program" export "$pg" --jsonl | python3 -c 'import json,sys; [print(json.dumps({k: v for k, v in json.loads(l).items() if k != "timing_ms"}, sort_keys=True)) for l in sys.stdin]' | sort >"$work/pg.jsonl"
"$program" export "$work/results.sqlite" --jsonl | python3 -c 'import json,sys; [print(json.dumps({k: v for k, v in json.loads(l).items() if k != "timing_ms"}, sort_keys=True)) for l in sys.stdin]' | sort >"$work/sqlite.jsonl"
if [[ "$pg_rows" == "$files" && "$pg_distinct" == "$files" && "$sqlite_rows" == "$files" ]] && cmp -s "$work/pg.jsonl" "$work/sqlite.jsonl"; then
  echo "smoke run passed: every file once in each store, and the two stores hold the same results"
else
  echo "smoke run FAILED" >&2
  exit 1
fi
