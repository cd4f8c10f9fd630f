#!/bin/bash
# A sheetflow sweep on a Slurm cluster: every task is one MPI rank of `sheetflow sweep`; rank 0 hands out
# the cases, every rank runs one at a time (--workers 1) and they spread over the allocation's nodes.
#
#   sbatch examples/slurm/sweep.sbatch examples/figure3.sweep.toml          # or any sweep file, or a sweep folder
#   sbatch examples/slurm/sweep.sbatch examples/figure3.sweep.toml -o /shared/runs/figure3
#
# Each rank needs (README "Sweeps"): the same sheetflow binary at the same path (or on PATH; $SHEETFLOW names
# it), the sweep's output folder on a file system every node mounts at the same path, and the files the cases
# name (sizes_file, initial_state.file, free-stream series) at the paths their resolved cases give.
# Submitting the same command again after a time limit, a crash or scancel continues the sweep: finished
# cases are kept, interrupted ones continue from their checkpoints.
#SBATCH --job-name=sheetflow-sweep
#SBATCH --ntasks=2                 # MPI ranks: cases run at once (one core each)
#SBATCH --cpus-per-task=1          # one thread per case (threads = 1 in the sweep file)
#SBATCH --time=02:00:00            # at the limit the sweep stops and resubmitting continues it
#SBATCH --signal=TERM@120          # SIGTERM 2 min before the limit: every case checkpoints and stops cleanly
#SBATCH --output=sheetflow-sweep-%j.log
set -euo pipefail

sweep="${1:?usage: sbatch sweep.sbatch SWEEP.toml|SWEEP_DIR [sheetflow sweep options]}"
shift
sheetflow="${SHEETFLOW:-sheetflow}"

# srun starts the ranks itself when this Slurm has a PMIx plugin that the MPI library speaks (Debian's
# slurm-wlm with Debian's OpenMPI: yes); SHEETFLOW_LAUNCHER=mpirun uses OpenMPI's own launcher inside the
# allocation instead (it reads the allocation from Slurm).
launcher="${SHEETFLOW_LAUNCHER:-auto}"
if [ "$launcher" = auto ]; then
  if srun --mpi=list 2>&1 | grep -q pmix; then launcher=srun; else launcher=mpirun; fi
fi
echo "sweep.sbatch: $SLURM_NTASKS ranks on $SLURM_JOB_NODELIST via $launcher: $sheetflow sweep $sweep $*"
case "$launcher" in
  srun) exec srun --mpi=pmix --kill-on-bad-exit=1 "$sheetflow" sweep "$sweep" --workers 1 "$@" ;;
  # --bind-to none: the cases are child processes of the ranks and would inherit a rank's one-core binding.
  mpirun) exec mpirun --bind-to none "$sheetflow" sweep "$sweep" --workers 1 "$@" ;;
  *) echo "sweep.sbatch: SHEETFLOW_LAUNCHER must be auto, srun or mpirun" >&2; exit 2 ;;
esac
