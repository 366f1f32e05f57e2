#!/usr/bin/env bash
# A cohort on a real SLURM (issue 15): munged, slurmctld and slurmd from Debian's packages started on
# this machine alone (their own configuration, key, ports and folders under a temporary folder,
# stopped when the test ends, however it ends), three phantoms made into a manifest, `batch --emit
# slurm` writing the job array, `sbatch --wait` running it, and every row's deck checked and one solved.
# Exit 77 (a skip, saying why) only where SLURM is not installed or cannot run (slurmd needs root).
# usage: slurm_cohort.sh OSTEOMESH_CLI
set -euo pipefail
cli=$1
for tool in munged slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool is not installed (packaging/install-deps.sh test installs munge, slurmd, slurmctld, slurm-client)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "SKIP: slurmd must run as root to start jobs, and this test runs as $(id -un)"; exit 77; }
work=$(mktemp -d /tmp/osteo-slurm-XXXXXX)
stop() {
  for pid in "$work/slurmd.pid" "$work/slurmctld.pid"; do [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null || true; done
  munged -s --socket="$work/munge.sock" >/dev/null 2>&1 || true
  sleep 1
  rm -rf "$work"
}
trap stop EXIT
mkdir -p "$work/state" "$work/spool" "$work/out"
head -c 1024 /dev/urandom > "$work/munge.key"
chmod 600 "$work/munge.key"
munged -f --socket="$work/munge.sock" --key-file="$work/munge.key" --log-file="$work/munged.log" \
  --pid-file="$work/munged.pid" --seed-file="$work/munged.seed"
host=$(hostname -s)
port=$((20000 + $$ % 20000))  # two test runs on one machine do not share ports
cat > "$work/slurm.conf" <<CONF
ClusterName=osteotest
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/munge
AuthInfo=socket=$work/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=4000 State=UNKNOWN
PartitionName=cohort Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for i in $(seq 1 30); do sinfo -h -o %t 2>/dev/null | grep -q idle && break; sleep 1; done
sinfo -h -o %t | grep -q idle || { echo "SKIP: the local SLURM did not come up:"; tail -3 "$work/slurmctld.log" "$work/slurmd.log"; exit 77; }
echo "slurm: node $host idle (slurmctld port $port)"

# The cohort: three phantoms (other noise, the same anatomy), one recipe from the scan to a deck.
for s in 1 2 3; do "$cli" phantom --seed $s --out "$work/p$s" >/dev/null; done
python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
r = json.load(open(f"{w}/p1/phantom-recipe.json"))
r["stages"] += [{"stage": "surface", "version": 1, "params": {}},
                {"stage": "tetgen", "version": 1, "params": {"size_mm": 3.0}},
                {"stage": "export", "version": 1, "params": {"formats": ["inp"]}}]
json.dump(r, open(f"{w}/deck.json", "w"), indent=2)
with open(f"{w}/cohort.csv", "w") as m:
    m.write("id,scan,truth\n")
    for s in (1, 2, 3): m.write(f"leg-{s},p{s}/phantom.nii.gz,p{s}/phantom-truth.nii.gz\n")
PY
"$cli" batch "$work/cohort.csv" --recipe "$work/deck.json" --out "$work/out" --emit slurm --cpus 1 --mem 1000M
grep -q -- '--array=1-3' "$work/out/batch.sbatch"
start=$(date +%s)
timeout 600 sbatch --wait "$work/out/batch.sbatch"
echo "slurm: the array of 3 tasks ran in $(( $(date +%s) - start )) s"
cat "$work/out/summary.csv"
for s in 1 2 3; do
  [ -f "$work/out/leg-$s/bone.inp" ] || { echo "FAIL: row leg-$s wrote no deck"; cat "$work/out/logs/row-$s.log" || true; exit 1; }
  grep -q "^leg-$s,.*,done," "$work/out/summary.csv" || { echo "FAIL: row leg-$s is not done in the summary"; exit 1; }
done
if command -v ccx >/dev/null; then
  (cd "$work/out/leg-2" && ccx -i bone >/dev/null) || { echo "FAIL: CalculiX did not solve leg-2's deck"; exit 1; }
  echo "slurm: CalculiX solved leg-2's deck"
fi
echo "slurm: 3 rows done, 3 decks"
