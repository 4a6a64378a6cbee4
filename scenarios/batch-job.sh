#!/bin/bash
# An example batch job for musculus on a cluster (Slurm syntax; PBS and LSF have the same ideas).
# Submit with `sbatch scenarios/batch-job.sh`, from the project folder. Nothing here is Slurm-only
# in musculus: the program stops cleanly on SIGTERM and SIGUSR1 as on Ctrl-C. It ends the current
# step, writes every output and a checkpoint, and exits with status 0. A job resubmitted after
# its time limit then continues from that checkpoint.
#
#SBATCH --job-name=musculus
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=00:30:00
# SIGUSR1 to this script 120 s before the time limit. The script `exec`s musculus, so musculus
# receives it. At the limit itself Slurm sends SIGTERM, which stops the run the same way.
#SBATCH --signal=B:USR1@120

set -eu
scenario=${1:-scenarios/baseline.prm}
out=${2:-output/batch-${SLURM_JOB_ID:-local}}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-2}

# Continue a stopped run, or start a new one.
if [ -f "$out/checkpoint.bin" ]; then
  exec build/musculus run --resume "$out" --no-plot
else
  exec build/musculus run "$scenario" -o "$out" --no-plot
fi
