#!/usr/bin/env bash
# A Slurm job array that runs an aurigasim sweep as N shards, one array task per shard.
#
# Submit (N shards = --array=1-N; OUT_DIR must be on a file system every node shares):
#   jid=$(sbatch --parsable --array=1-8 scripts/sweep-slurm.sbatch SWEEP.yaml OUT_DIR)
#   sbatch --dependency=afterany:$jid scripts/sweep-slurm.sbatch --merge OUT_DIR 8
# Each task writes OUT_DIR/shard-I (its runs and a partial results.csv); the merge job joins
# them into OUT_DIR (results.csv, heatmap.png, best.yaml), identical to a single-machine sweep.
# A task that was killed (time limit, preemption, scancel) is finished by resubmitting the same
# array: every task runs with --resume, so finished runs are skipped. The merge refuses to merge
# while a shard is unfinished (exit 1), so a partial sweep is never merged silently.
#
# Files beside the results: OUT_DIR/slurm-array.txt, written by the first task to start (the
# shard count, the sweep file and its sha256, the host); OUT_DIR/shard-I/slurm-task.txt, written
# by task I when its shard finished. The merge job needs both: a missing slurm-array.txt means
# no task's output is visible on the merge node, i.e. OUT_DIR is not shared between the nodes.
#
# Environment: AURIGASIM (the binary; default: build/sim/aurigasim beside this script, then PATH),
# SWEEP_JOBS (parallel runs per task; default: $SLURM_CPUS_PER_TASK, else 1).
# Exit status: 0 done, 1 the merge found unfinished shards, 2 bad input (the log says which),
# else the status of aurigasim.
#SBATCH --job-name=aurigasim-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=1G
#SBATCH --time=02:00:00
#SBATCH --output=aurigasim-sweep-%A_%a.log
set -euo pipefail

die() { echo "sweep-slurm: error: $*" >&2; exit "${2:-2}"; }
host="$(hostname)"

# the submitted copy lives in Slurm's spool: find the source tree from the submit folder
root="${SLURM_SUBMIT_DIR:-$(cd "$(dirname "$0")/.." && pwd)}"
aurigasim="${AURIGASIM:-}"
if [[ -z "$aurigasim" ]]; then
  if [[ -x "$root/build/sim/aurigasim" ]]; then aurigasim="$root/build/sim/aurigasim"
  else aurigasim="$(command -v aurigasim || true)"; fi
fi
[[ -n "$aurigasim" && -x "$aurigasim" ]] || die "no aurigasim binary on $host (set AURIGASIM=/path/to/aurigasim)"
export CI=1   # plain progress lines in the log, no progress bar

# key=value lines of a marker file
marker_get() { sed -n "s/^$2=//p" "$1" | head -n 1; }

if [[ "${1:-}" == "--merge" ]]; then
  [[ $# -eq 3 ]] || die "usage: sweep-slurm.sbatch --merge OUT_DIR N"
  out="$2" n="$3"
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || die "--merge $out $n: N must be a positive integer (the array's size)"
  marker="$out/slurm-array.txt"
  if [[ ! -f "$marker" ]]; then
    die "$marker: missing on $host. The first array task writes it when it starts, so either no task of the array ran (see their logs), or $out is not on a file system shared between the nodes (node-local such as /tmp or a local disk): give sbatch an OUT_DIR that every node sees at the same path (e.g. NFS, Lustre, /home)"
  fi
  shards="$(marker_get "$marker" shards)"
  [[ "$shards" == "$n" ]] || die "$marker: the sweep in $out was cut into $shards shards (--array=1-$shards), not $n: merge with --merge $out $shards"
  first_host="$(marker_get "$marker" host)"
  unfinished=()
  for i in $(seq 1 "$n"); do
    [[ -f "$out/shard-$i/slurm-task.txt" ]] || unfinished+=("$i")
  done
  if [[ ${#unfinished[@]} -gt 0 ]]; then
    echo "sweep-slurm: error: not merging $out: ${#unfinished[@]} of $n shards did not finish: ${unfinished[*]}" >&2
    echo "sweep-slurm:   (no $out/shard-I/slurm-task.txt: the array task was cancelled, hit its time limit or failed; see its log)" >&2
    if [[ "$first_host" != "$host" ]]; then
      echo "sweep-slurm:   the first task ran on $first_host, this merge on $host: if those tasks ran on other nodes and did finish, $out is not shared between the nodes" >&2
    fi
    echo "sweep-slurm:   resubmit the same array (finished runs are kept, --resume), then this merge" >&2
    exit 1
  fi
  dirs=()
  for i in $(seq 1 "$n"); do dirs+=("$out/shard-$i"); done
  echo "sweep-slurm: merging $n shards of $(marker_get "$marker" sweep) into $out on $host"
  exec "$aurigasim" merge "${dirs[@]}" --out "$out"
fi

[[ $# -eq 2 ]] || die "usage: sbatch --array=1-N sweep-slurm.sbatch SWEEP.yaml OUT_DIR"
sweep="$1" out="$2"
[[ -n "${SLURM_ARRAY_TASK_ID:-}" ]] || die "not a job array task: submit with sbatch --array=1-N"
# the array must be exactly 1-N: shard I of N is task I, and N is the array's size
min="${SLURM_ARRAY_TASK_MIN:-}" max="${SLURM_ARRAY_TASK_MAX:-}" count="${SLURM_ARRAY_TASK_COUNT:-}"
step="${SLURM_ARRAY_TASK_STEP:-1}"
[[ -n "$min" && -n "$max" && -n "$count" ]] || die "SLURM_ARRAY_TASK_MIN/MAX/COUNT unset: cannot tell the number of shards"
if [[ "$min" != 1 || "$count" != "$max" || "$step" != 1 ]]; then
  die "the array must be 1-N (--array=1-$count, optionally with %limit), got task ids $min..$max, $count tasks, step $step: shard I of N runs as task I, so every id from 1 to N must be there once"
fi
shard="$SLURM_ARRAY_TASK_ID"
jobs="${SWEEP_JOBS:-${SLURM_CPUS_PER_TASK:-1}}"
[[ -f "$sweep" ]] || die "$sweep: no such sweep file on $host (submit folder $root)"
sweep="$(realpath "$sweep")"
sha="$(sha256sum "$sweep" | cut -d' ' -f1)"
mkdir -p "$out"
out="$(realpath "$out")"

# the marker: written once, by the first task to start; later tasks and resubmissions check it
marker="$out/slurm-array.txt"
if [[ ! -f "$marker" ]]; then
  # a task of this array that completed wrote the marker before it ran: when this task does not
  # see it, the two do not share OUT_DIR (asks Slurm, when scontrol answers on this node)
  done_task="$(scontrol -o show job "${SLURM_ARRAY_JOB_ID:-}" 2>/dev/null |
    sed -nE 's/.*ArrayTaskId=([0-9]+) .*JobState=COMPLETED .*NodeList=([^ ]+).*/\1 on \2/p' | head -n 1 || true)"
  if [[ -n "$done_task" ]]; then
    die "$marker: missing on $host, though task $done_task of array job ${SLURM_ARRAY_JOB_ID} completed and wrote it: $out is not on a file system shared between the nodes (node-local such as /tmp or a local disk): give sbatch an OUT_DIR that every node sees at the same path (e.g. NFS, Lustre, /home)"
  fi
  tmp="$marker.$host.$$"
  printf 'shards=%s\nsweep=%s\nsweep_sha256=%s\nhost=%s\narray_job=%s\nfirst_task=%s\nwritten=%s\n' \
    "$count" "$sweep" "$sha" "$host" "${SLURM_ARRAY_JOB_ID:-}" "$shard" "$(date -u +%FT%TZ)" >"$tmp"
  # link(2) fails when another task won the race: then its marker is checked like any other
  ln "$tmp" "$marker" 2>/dev/null || true
  rm -f "$tmp"
  [[ -f "$marker" ]] || die "cannot create $marker on $host (is $out writable? does its file system support hard links?)"
fi
prev_shards="$(marker_get "$marker" shards)"
prev_sha="$(marker_get "$marker" sweep_sha256)"
if [[ "$prev_sha" != "$sha" ]]; then
  die "$out holds another sweep: $marker names $(marker_get "$marker" sweep) (sha256 $prev_sha), this array runs $sweep (sha256 $sha): use another OUT_DIR (or delete $out)"
fi
if [[ "$prev_shards" != "$count" ]]; then
  die "$out was cut into $prev_shards shards by array job $(marker_get "$marker" array_job) ($marker), this array has $count tasks: resubmit with --array=1-$prev_shards, or use another OUT_DIR"
fi

shard_dir="$out/shard-$shard"
mkdir -p "$shard_dir"
rm -f "$shard_dir/slurm-task.txt"
echo "sweep-slurm: shard $shard/$count of $sweep on $host, $jobs jobs, into $shard_dir"
set +e
"$aurigasim" sweep "$sweep" --shard "$shard/$count" --jobs "$jobs" --out "$shard_dir" --resume
status=$?
set -e
if [[ $status -ne 0 ]]; then
  echo "sweep-slurm: error: shard $shard/$count failed (aurigasim exit $status, messages above); fix it and resubmit the array" >&2
  exit "$status"
fi
printf 'array_job=%s\ntask=%s\nhost=%s\nfinished=%s\n' "${SLURM_ARRAY_JOB_ID:-}" "$shard" "$host" \
  "$(date -u +%FT%TZ)" >"$shard_dir/slurm-task.txt.tmp"
mv -f "$shard_dir/slurm-task.txt.tmp" "$shard_dir/slurm-task.txt"
