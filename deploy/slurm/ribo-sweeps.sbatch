#!/usr/bin/env bash
# Many sweeps as one job array: array task i runs the i-th sweep file of LIST (one path a line;
# blank lines and '#' comments skipped) into OUT_BASE/NAME, NAME being the file's name without
# .txtpb, each in its own allocation of --ntasks (one master, the rest workers).
#
#   n=$(grep -cv '^\s*\(#\|$\)' sweeps.list)
#   sbatch --array=0-$((n - 1)) --ntasks=17 deploy/slurm/ribo-sweeps.sbatch sweeps.list out
#
# Each task is ribo-sweep.sbatch (same environment, same requeue and resume behaviour): a task
# requeued, or the array submitted again, resumes its sweep; finished sweeps are skipped.
#
#SBATCH --job-name=ribo-sweeps
#SBATCH --array=0-2
#SBATCH --ntasks=9
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --signal=B:USR1@300
#SBATCH --output=ribo-sweeps-%A_%a.out
set -uo pipefail

[[ $# -eq 2 ]] || { echo "usage: sbatch --array=0-N [options] ribo-sweeps.sbatch LIST OUT_BASE" >&2; exit 2; }
[[ -n "${SLURM_ARRAY_TASK_ID:-}" ]] || { echo "ribo-sweeps: submit with sbatch --array" >&2; exit 2; }
list=$(realpath -m "$1")
mapfile -t sweeps < <(grep -v '^[[:space:]]*\(#\|$\)' "$list")
index=$SLURM_ARRAY_TASK_ID
if (( index >= ${#sweeps[@]} )); then
  echo "ribo-sweeps: task $index, but $list lists ${#sweeps[@]} sweeps" >&2
  exit 2
fi
sweep=${sweeps[$index]}
[[ "$sweep" == /* ]] || sweep="$(dirname "$list")/$sweep"  # Relative to the list.
name=$(basename "$sweep" .txtpb)
root=${RIBO_ROOT:-${SLURM_SUBMIT_DIR:-$PWD}}
export RIBO_ROOT=$root
exec bash "$root/deploy/slurm/ribo-sweep.sbatch" "$sweep" "$2/$name"
