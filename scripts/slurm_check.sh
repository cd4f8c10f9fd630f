#!/usr/bin/env bash
# Proves the README's Slurm recipe on this machine: starts a one-node Slurm (controller and node on localhost,
# munge for authentication, no cgroups), submits examples/slurm/sweep.sbatch on the tiny sweep
# examples/slurm/tiny.sweep.toml with two ranks, waits for it, checks sweep.csv against a serial run of the same
# sweep and that both ranks ran cases, and stops the daemons. Installs slurm-wlm and munge (Debian) if missing.
#
#   scripts/slurm_check.sh [BUILD_DIR]          (default build; run as root; 20 s once installed)
#   SHEETFLOW_LAUNCHER=mpirun scripts/slurm_check.sh   # the mpirun-inside-the-allocation variant
#   scripts/slurm_check.sh --if-installed BUILD_DIR    # CTest: exit 77 (skipped) without Slurm or root
#
# Everything it writes is in one scratch folder (removed at the end unless KEEP=1). It uses two free ports and
# its own munge socket, so it does not touch a Slurm or munge already running (nor another copy of itself).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
if [ "${1:-}" = --if-installed ]; then
  shift
  for tool in slurmctld slurmd munged sbatch mpirun; do
    command -v "$tool" >/dev/null || { echo "slurm_check: skipped: no $tool (scripts/slurm_check.sh installs it)"; exit 77; }
  done
  [ "$(id -u)" = 0 ] || { echo "slurm_check: skipped: needs root (it starts slurmd)"; exit 77; }
fi
build="$(cd "${1:-build}" && pwd)"
sheetflow="$build/sheetflow"
[ -x "$sheetflow" ] || { echo "slurm_check: no $sheetflow; build first (cmake -S . -B build && cmake --build build)" >&2; exit 2; }

need=()
for p in slurm-wlm munge openmpi-bin; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if ((${#need[@]})); then
  echo "slurm_check: installing ${need[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

scratch="$(mktemp -d /tmp/sheetflow-slurm-check.XXXXXX)"
host="$(hostname -s)"
pids=()
cleanup() {
  # This check's jobs first (SLURM_CONF points at its own controller): a step still running keeps slurmd from
  # stopping, and a stopped slurmd leaves its step daemon behind.
  if [ -n "${SLURM_CONF:-}" ]; then
    jobs_left="$(squeue -h -o %i 2>/dev/null || true)"
    [ -z "$jobs_left" ] || scancel $jobs_left 2>/dev/null || true
  fi
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  # The daemons get 10 s to stop, then are killed, with any step daemon of this check's cluster (found by the
  # SLURM_CONF in its environment) they left behind.
  for _ in $(seq 50); do
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.2
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  for s in $(pgrep -f '^slurmstepd' 2>/dev/null || true); do
    tr '\0' '\n' <"/proc/$s/environ" 2>/dev/null | grep -qx "SLURM_CONF=$scratch/slurm.conf" && kill -KILL "$s" 2>/dev/null || true
  done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  if [ "${KEEP:-0}" = 1 ]; then echo "slurm_check: kept $scratch"; else rm -rf "$scratch"; fi
}
trap cleanup EXIT
mkdir -p "$scratch"/{munge,state,spool,out}

# munge with its own socket, pid, log and seed files; the key is the system's (created by the munge package).
munged --foreground --force --socket="$scratch/munge/munge.socket.2" --pid-file="$scratch/munge/munged.pid" \
  --log-file="$scratch/munge/munged.log" --seed-file="$scratch/munge/munged.seed" >"$scratch/munged.out" 2>&1 &
pids+=($!)

# Two consecutive ports nobody listens on.
listening="$(ss -Htln 2>/dev/null | awk '{print $4}' | sed 's/.*://' | sort -u)"
port=$(( 20000 + RANDOM % 20000 ))
while grep -qx -e "$port" -e "$((port + 1))" <<<"$listening"; do port=$((port + 2)); done

cat >"$scratch/slurm.conf" <<CONF
# One node on localhost, controller and node; no cgroups (proctrack/linuxproc, task/none).
ClusterName=sheetflowcheck
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$scratch/munge/munge.socket.2
CredType=cred/munge
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/slurmctld.log
SlurmdLogFile=$scratch/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=30 State=UP
CONF
export SLURM_CONF="$scratch/slurm.conf"
for _ in $(seq 50); do [ -S "$scratch/munge/munge.socket.2" ] && break; sleep 0.1; done
slurmctld -D -c >"$scratch/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N "$host" >"$scratch/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo -h -o %t 2>/dev/null | grep -q idle && break
  sleep 0.3
done
sinfo -h -o %t | grep -q idle || { echo "slurm_check: the node never became idle; see $scratch/*.log" >&2; KEEP=1; exit 1; }
echo "slurm_check: Slurm $(sinfo -V | cut -d' ' -f2) up on $host ($(nproc) CPUs); srun MPI plugins: $(srun --mpi=list 2>&1 | tr -s ' \n' ' ')"

# The job runs as this user; OpenMPI refuses root without these (mpirun variant only).
export SHEETFLOW="$sheetflow" OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd "$scratch"
start=$(date +%s)
status=0
sbatch --wait --output="$scratch/job.log" --time=10 "$root/examples/slurm/sweep.sbatch" \
  "$root/examples/slurm/tiny.sweep.toml" -o "$scratch/out/slurm" || status=$?
echo "slurm_check: the job ended with status $status after $(( $(date +%s) - start )) s; its log:"
sed 's/^/  | /' "$scratch/job.log"
[ "$status" = 0 ] || { KEEP=1; exit 1; }

"$sheetflow" sweep "$root/examples/slurm/tiny.sweep.toml" -o "$scratch/out/serial" -q >/dev/null
cmp "$scratch/out/slurm/sweep.csv" "$scratch/out/serial/sweep.csv" ||
  { echo "slurm_check: sweep.csv differs from a serial run's" >&2; KEEP=1; exit 1; }
ranks="$(cat "$scratch"/out/slurm/cases/*/status.toml | grep -o 'rank = [0-9]*' | sort -u | tr '\n' ' ')"
case "$ranks" in
  *"rank = 0"*"rank = 1"*) ;;
  *) echo "slurm_check: expected cases on ranks 0 and 1, got: $ranks" >&2; KEEP=1; exit 1 ;;
esac
# srun without an MPI plugin starts two independent processes: each would run the whole sweep; refused.
if srun -n 2 --mpi=none "$sheetflow" sweep "$root/examples/slurm/tiny.sweep.toml" -o "$scratch/out/none" \
  >"$scratch/none.log" 2>&1; then
  echo "slurm_check: srun --mpi=none was not refused" >&2; KEEP=1; exit 1
fi
grep -q "tasks without an MPI plugin" "$scratch/none.log" ||
  { echo "slurm_check: srun --mpi=none failed for another reason:" >&2; cat "$scratch/none.log" >&2; KEEP=1; exit 1; }
echo "slurm_check: ok: sweep.csv of the two-rank Slurm job equals a serial run's; cases ran on $ranks;" \
  "srun --mpi=none is refused"
