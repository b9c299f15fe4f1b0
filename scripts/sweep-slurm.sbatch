#!/usr/bin/env bash
# A Slurm job array that runs an aurigasim sweep as N shards, one array task per shard.
#
# Submit (N shards = --array=1-N; every task must see the same file system):
#   jid=$(sbatch --parsable --array=1-8 scripts/sweep-slurm.sbatch SWEEP.yaml OUT_DIR)
#   sbatch --dependency=afterany:$jid scripts/sweep-slurm.sbatch --merge OUT_DIR 8
# Each task writes OUT_DIR/shard-I (its runs and a partial results.csv); the merge job joins
# them into OUT_DIR (results.csv, heatmap.png, best.yaml), identical to a single-machine sweep.
# A task that was killed (time limit, preemption) is resumed by resubmitting the same array:
# every task runs with --resume, so finished runs are skipped.
#
# Environment: AURIGASIM (the binary; default: build/sim/aurigasim beside this script, then PATH),
# SWEEP_JOBS (parallel runs per task; default: $SLURM_CPUS_PER_TASK, else 1).
#SBATCH --job-name=aurigasim-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=1G
#SBATCH --time=02:00:00
#SBATCH --output=aurigasim-sweep-%A_%a.log
set -euo pipefail

die() { echo "sweep-slurm: $*" >&2; exit 2; }

# the submitted copy lives in Slurm's spool: find the source tree from the submit folder
root="${SLURM_SUBMIT_DIR:-$(cd "$(dirname "$0")/.." && pwd)}"
aurigasim="${AURIGASIM:-}"
if [[ -z "$aurigasim" ]]; then
  if [[ -x "$root/build/sim/aurigasim" ]]; then aurigasim="$root/build/sim/aurigasim"
  else aurigasim="$(command -v aurigasim || true)"; fi
fi
[[ -n "$aurigasim" && -x "$aurigasim" ]] || die "no aurigasim binary (set AURIGASIM=/path/to/aurigasim)"
export CI=1   # plain progress lines in the log, no progress bar

if [[ "${1:-}" == "--merge" ]]; then
  [[ $# -eq 3 ]] || die "usage: sweep-slurm.sbatch --merge OUT_DIR N"
  out="$2" n="$3"
  dirs=()
  for i in $(seq 1 "$n"); do
    [[ -f "$out/shard-$i/sweep.yaml" ]] || die "$out/shard-$i: missing (did array task $i run?)"
    dirs+=("$out/shard-$i")
  done
  exec "$aurigasim" merge "${dirs[@]}" --out "$out"
fi

[[ $# -eq 2 ]] || die "usage: sbatch --array=1-N sweep-slurm.sbatch SWEEP.yaml OUT_DIR"
sweep="$1" out="$2"
[[ -n "${SLURM_ARRAY_TASK_ID:-}" ]] || die "not a job array task: submit with sbatch --array=1-N"
min="${SLURM_ARRAY_TASK_MIN:-1}"
[[ "$min" == 1 ]] || die "the array must start at 1 (--array=1-N), got --array=$min-..."
count="${SLURM_ARRAY_TASK_MAX:-${SLURM_ARRAY_TASK_COUNT:-}}"
[[ -n "$count" ]] || die "cannot tell the number of shards (SLURM_ARRAY_TASK_MAX unset)"
shard="$SLURM_ARRAY_TASK_ID"
jobs="${SWEEP_JOBS:-${SLURM_CPUS_PER_TASK:-1}}"

echo "sweep-slurm: shard $shard/$count of $sweep on $(hostname), $jobs jobs, into $out/shard-$shard"
exec "$aurigasim" sweep "$sweep" --shard "$shard/$count" --jobs "$jobs" --out "$out/shard-$shard" --resume
