#!/usr/bin/env bash
# scripts/sweep-slurm.sbatch on a real (one-node) Slurm cluster started by scripts/slurm-local.
#
#   sweep_slurm_test.sh CASE STATE_DIR AURIGASIM SOURCE_DIR
#
# CASE: up | array | faults | bad-input | not-shared | down. `up` starts the cluster (the CTest
# fixture's setup) and records it in STATE_DIR; the other cases use it; `down` stops it.
# Where the daemons cannot start, `up` and every case exit 77 (CTest: skipped) with the reason,
# unless AURIGA_SLURM_REQUIRE=1 (CI), which makes that a failure.
set -euo pipefail

case_name="$1" state="$2" exe="$3" src="$4"
sbatch_script="$src/scripts/sweep-slurm.sbatch"
export CI=1 AURIGASIM="$exe"

fail() { echo "FAIL: $*" >&2; exit 1; }
skip() {
  if [[ "${AURIGA_SLURM_REQUIRE:-0}" == 1 ]]; then fail "(AURIGA_SLURM_REQUIRE=1) $*"; fi
  echo "SKIP: $*" >&2
  exit 77
}
now() { date +%s.%N; }

# A run of these tests (one ctest process: the parent of every case) owns STATE_DIR from `up` to
# `down`. Two runs on one build tree (a rerun started while an interrupted one still polls) would
# share STATE_DIR: the older one's `scancel --user` and `rm -rf` hit the newer one's jobs and
# files (session 4's CI rehearsal: a frozen task CANCELLED instead of TIMEOUT, a log rewritten by
# the other run). So each case checks that it belongs to the run that started the cluster.
# The id is the parent's pid and start time (a reused pid is another process).
run_id() { echo "$PPID:$(sed 's/.*) //' "/proc/$PPID/stat" 2>/dev/null | awk '{ print $20 }')"; }
run_alive() {
  local pid="${1%%:*}" start="${1#*:}"
  [[ -n "$pid" && -r "/proc/$pid/stat" ]] || return 1
  [[ "$(sed 's/.*) //' "/proc/$pid/stat" 2>/dev/null | awk '{ print $20 }')" == "$start" ]]
}
run_owner_check() {
  local owner
  owner="$(cat "$state/owner" 2>/dev/null || true)"
  [[ "$owner" == "$(run_id)" ]] ||
    fail "$state belongs to another run of the slurm tests (process ${owner%%:*}: $(tr '\0' ' ' <"/proc/${owner%%:*}/cmdline" 2>/dev/null || echo gone)), not to this one (process $PPID): two runs on one build tree cancel each other's jobs; run one at a time"
}

# the fixture's cluster
use_cluster() {
  [[ -f "$state/skip" ]] && skip "$(cat "$state/skip")"
  [[ -f "$state/slurm_conf" ]] || fail "no cluster: run the slurm_cluster_up test first (ctest -L slurm does)"
  run_owner_check
  SLURM_CONF="$(cat "$state/slurm_conf")"
  export SLURM_CONF
  scontrol ping >/dev/null 2>&1 || fail "the cluster of $SLURM_CONF does not answer: $(tail -n 5 "$(dirname "$SLURM_CONF")/log/slurmctld.log")"
  private_tmp="$(cat "$state/private_tmp")"
  # jobs left by a case that failed would compete with this one (the cluster is the test's own)
  scancel --user="$(id -un)" 2>/dev/null || true
  local left
  left="$(squeue -h -o %A 2>/dev/null | sort -u | paste -sd, -)"
  [[ -z "$left" ]] || wait_jobs 60 "$left"
}

# a small sweep file: NAME, then the vary lines
write_sweep() {
  local file="$1" name="$2"
  shift 2
  {
    echo "name: $name"
    echo "base: $src/scenarios/paper_fig8_full.yaml"
    echo 'set: ["camera.width_px=320", "camera.height_px=240", "outputs.plot=false", "outputs.track_png=false"]'
    echo "vary:"
    printf '  - %s\n' "$@"
  } >"$file"
}

# submit: prints the job id; the log goes to LOGDIR/<name>-<job>_<task>.log
submit() {
  local logdir="$1" name="$2"
  shift 2
  mkdir -p "$logdir"
  sbatch --parsable --job-name="$name" --output="$logdir/$name-%A_%a.log" "$@"
}

# waits until none of the jobs is pending or running (a failed squeue is asked again)
wait_jobs() {
  local timeout_s="$1" jobs="$2" t0 queued
  t0="$(date +%s)"
  while :; do
    if queued="$(squeue -h -j "$jobs" -o %i 2>/dev/null)" && [[ -z "$queued" ]]; then return 0; fi
    if (($(date +%s) - t0 > timeout_s)); then
      squeue -j "$jobs" >&2 || true
      fail "jobs $jobs still queued or running after $timeout_s s"
    fi
    sleep 1
  done
}

# "TASK STATE EXIT" per job record (TASK is N/A for a job that is not an array)
job_states() {
  scontrol -o show job "$1" | sed -E 's/.*ArrayTaskId=([^ ]+).*JobState=([^ ]+).*ExitCode=([^ ]+).*/\1 \2 \3/;
    t; s/.*JobState=([^ ]+).*ExitCode=([^ ]+).*/N\/A \1 \2/' | sort -n
}
# WANT_EXIT may be a glob: a task killed by a signal ends 0:15, or 143:0 when its shell exited on it
expect_state() {
  local jid="$1" task="$2" want_state="$3" want_exit="$4" got
  got="$(job_states "$jid" | awk -v t="$task" '$1 == t { print $2, $3 }')"
  # shellcheck disable=SC2053
  [[ "$got" == $want_state\ $want_exit ]] ||
    fail "job $jid task $task: expected $want_state $want_exit, got '${got:-no record}' (all: $(job_states "$jid" | tr '\n' ';'))"
}
expect_log() {
  local log="$1" pattern="$2"
  [[ -f "$log" ]] || fail "no log $log"
  grep -qF -- "$pattern" "$log" || { cat "$log" >&2; fail "$log does not say: $pattern"; }
}

# rows of results.csv whose status column is ok
ok_rows() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "status") c = i; next } $c == "ok"' "$1" | wc -l
}

# finished runs of a sweep folder: "path size sha256 mtime" of every runs/*/metrics.json
finished_runs() {
  local f
  for f in "$1"/shard-*/runs/*/metrics.json; do
    [[ -f "$f" ]] && echo "$f $(sha256sum <"$f" | cut -c1-16) $(stat -c %.9Y "$f")"
  done
  return 0
}

case "$case_name" in
  up)
    # another run still owns this folder: refuse (it would cancel this run's jobs and vice versa)
    if [[ -f "$state/owner" ]] && owner="$(cat "$state/owner")" && [[ "$owner" != "$(run_id)" ]] && run_alive "$owner"; then
      fail "$state is in use by another run of the slurm tests that is still running (process ${owner%%:*}: $(tr '\0' ' ' <"/proc/${owner%%:*}/cmdline" 2>/dev/null)): wait for it or stop it (kill ${owner%%:*}), then rerun"
    fi
    # a cluster left by a run that was killed before its `down`
    if [[ -f "$state/slurm_conf" ]]; then
      left="$(dirname "$(cat "$state/slurm_conf")")"
      if [[ -f "$left/slurm.conf" ]]; then
        echo "stopping the cluster in $left, left by an interrupted run" >&2
        "$src/scripts/slurm-local" down --dir "$left" || fail "could not stop the cluster in $left left by an interrupted run"
      fi
    fi
    rm -rf "$state"
    mkdir -p "$state"
    run_id >"$state/owner"
    for exe_name in slurmctld slurmd sbatch munged; do
      if ! command -v "$exe_name" >/dev/null; then
        echo "$exe_name is not installed (scripts/install-deps --slurm)" >"$state/skip"
        skip "$(cat "$state/skip")"
      fi
    done
    # private /tmp per job (node-local /tmp as on a real cluster) needs root for the mounts
    args=() private=0
    # (not when this tree lives under /tmp itself: the jobs would not see it)
    case "$(realpath "$src")/ $(realpath "$PWD")/" in
      /tmp/*|*" /tmp/"*) ;;
      *) if [[ "$(id -u)" == 0 ]]; then args=(--private-tmp); private=1; fi ;;
    esac
    start_cluster() {
      set +e
      line="$("$src/scripts/slurm-local" up "$@" 2>>"$state/up.err")"
      rc=$?
      set -e
    }
    : >"$state/up.err"
    start_cluster "${args[@]}"
    if [[ $private -eq 1 ]]; then
      # job_container/tmpfs needs mount namespaces: a container without CAP_SYS_ADMIN starts the
      # daemons but fails every job (or drains the node). A probe job must run in its private
      # /tmp; else the cluster starts again without it (and the not-shared case skips).
      why=""
      if [[ $rc -ne 0 ]]; then
        why="the daemons did not start with job_container/tmpfs"
      elif ! SLURM_CONF="${line#export SLURM_CONF=}" timeout 180 sbatch --wait --quiet --output=/dev/null --time=2 \
          --job-name=probe --wrap='test -w /tmp && test -w /dev/shm' >>"$state/up.err" 2>&1; then
        why="a probe job with a private /tmp did not run"
        probe_dir="$(dirname "${line#export SLURM_CONF=}")"
        tail -n 20 "$probe_dir/log/slurmd.log" "$probe_dir/log/slurmctld.log" >>"$state/up.err" 2>&1 || true
        "$src/scripts/slurm-local" down --dir "$probe_dir" >>"$state/up.err" 2>&1 || true
      fi
      if [[ -n "$why" ]]; then
        echo "$why here; starting the cluster without a private /tmp per job" | tee -a "$state/up.err" >&2
        private=0
        start_cluster
      fi
    fi
    cat "$state/up.err" >&2
    if [[ $rc -ne 0 ]]; then
      echo "the Slurm daemons cannot start here: $(tail -n 1 "$state/up.err")" >"$state/skip"
      skip "$(cat "$state/skip")"
    fi
    echo "${line#export SLURM_CONF=}" >"$state/slurm_conf"
    echo "$private" >"$state/private_tmp"
    export SLURM_CONF="${line#export SLURM_CONF=}"
    sinfo
    ;;

  down)
    [[ -f "$state/slurm_conf" ]] || { echo "no cluster to stop"; exit 0; }
    run_owner_check
    SLURM_CONF="$(cat "$state/slurm_conf")"
    export SLURM_CONF
    "$src/scripts/slurm-local" down
    rm -f "$state/slurm_conf" "$state/owner"
    ;;

  array)
    # 4 shards as an array plus the dependent merge give the results.csv of --jobs 2
    use_cluster
    d="$state/array"
    rm -rf "$d"
    mkdir -p "$d"
    d="$(realpath "$d")"
    write_sweep "$d/small.yaml" slurm_small \
      '{key: stack.controller.k_distance, values: ["2.0", "3.0", "4.0", "5.0"]}' \
      '{key: stack.controller.k_angle, values: ["0.6", "1.2"]}'
    sed -i 's/^set: \[/set: ["duration_s=1.0", /' "$d/small.yaml"
    t0="$(now)"
    "$exe" sweep "$d/small.yaml" --jobs 2 --out "$d/single" 2>"$d/single.log" || { cat "$d/single.log" >&2; fail "the --jobs 2 sweep failed"; }
    t1="$(now)"
    # one CPU per task: the node's 2 CPUs run 2 tasks at a time, the parallelism of --jobs 2
    jid="$(submit "$d/logs" shard --array=1-4 --cpus-per-task=1 --mem-per-cpu=1G --time=10 \
      "$sbatch_script" "$d/small.yaml" "$d/out")"
    mid="$(submit "$d/logs" merge --dependency="afterany:$jid" --cpus-per-task=1 --time=5 \
      "$sbatch_script" --merge "$d/out" 4)"
    wait_jobs 600 "$jid,$mid"
    t2="$(now)"
    for i in 1 2 3 4; do
      expect_state "$jid" "$i" COMPLETED 0:0
      expect_log "$d/logs/shard-${jid}_$i.log" "sweep-slurm: shard $i/4 of $d/small.yaml on"
      [[ -f "$d/out/shard-$i/slurm-task.txt" ]] || fail "shard $i left no slurm-task.txt"
    done
    expect_state "$mid" N/A COMPLETED 0:0
    cmp "$d/single/results.csv" "$d/out/results.csv" ||
      { diff "$d/single/results.csv" "$d/out/results.csv" >&2 || true; fail "the merged results.csv differs from --jobs 2"; }
    n="$(ok_rows "$d/out/results.csv")"
    [[ "$n" == 8 ]] || fail "expected 8 ok runs in the merged results.csv, got $n"
    [[ -f "$d/out/heatmap.png" && -f "$d/out/best.yaml" ]] || fail "the merge wrote no heatmap.png or best.yaml"
    awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "wall time, 8 runs of 1 s: --jobs 2 %.1f s, Slurm array of 4 shards + merge %.1f s (ratio %.2f)\n", b - a, c - b, (c - b) / (b - a) }' | tee "$d/timing.txt"
    ;;

  faults)
    # task 2 cancelled mid-run, task 3 over its time limit: the merge refuses, resubmitting the
    # array completes the sweep, keeps every run that had finished, and the merged results.csv
    # is the one of an uninterrupted --jobs 2 sweep
    use_cluster
    d="$state/faults"
    rm -rf "$d"
    mkdir -p "$d"
    d="$(realpath "$d")"
    # 12 runs; shard I runs the I-th duration (the last key varies fastest), 3 runs each: shards 2
    # and 3 the longer ones, so that a run of theirs takes long enough to be interrupted
    write_sweep "$d/faults.yaml" slurm_faults \
      '{key: stack.controller.k_distance, values: ["2.0", "3.0", "4.0"]}' \
      '{key: duration_s, values: ["2.0", "8.0", "8.5", "2.5"]}'
    "$exe" sweep "$d/faults.yaml" --jobs 2 --out "$d/single" 2>"$d/single.log" ||
      { cat "$d/single.log" >&2; fail "the --jobs 2 sweep failed"; }
    # a limit of 10 minutes per task, room for every run on a loaded machine (a one-minute limit
    # at submission timed out tasks 1 and 4, or task 2 before its first run, when the machine was
    # slow); task 3's limit is lowered to one minute below, once it is frozen
    jid="$(submit "$d/logs" shard --array=1-4 --cpus-per-task=1 --time=10 "$sbatch_script" "$d/faults.yaml" "$d/out")"
    mid="$(submit "$d/logs" merge --dependency="afterany:$jid" --cpus-per-task=1 --time=5 \
      "$sbatch_script" --merge "$d/out" 4)"
    # once a task has finished its first run (two to go): task 2 is cancelled; task 3 is frozen
    # (SIGSTOP to every process of the task, through Slurm) and its time limit set to one minute,
    # so that it overruns its limit however fast or slow this machine is, as a task whose --time
    # was too short does. Waiting is by the task's own state, no fixed sleep: a task that ended
    # before its first run is a failure at once, with its log.
    first_run_of() {
      local t0 st
      t0="$(date +%s)"
      until compgen -G "$d/out/shard-$1/runs/*/metrics.json" >/dev/null; do
        st="$(squeue -h -j "${jid}_$1" -o %T 2>/dev/null)" || st=unknown
        case "$st" in
          PENDING|CONFIGURING|RUNNING|unknown) ;;
          *) cat "$d/logs/shard-${jid}_$1.log" >&2 2>/dev/null || true
             fail "task $1 of job $jid is ${st:-gone} before it finished its first run" ;;
        esac
        (($(date +%s) - t0 < 900)) || fail "shard $1 finished no run in 900 s"
        sleep 0.2
      done
    }
    first_run_of 2
    scancel "${jid}_2"
    first_run_of 3
    scancel --full --signal=STOP "${jid}_3"
    scontrol update JobId="${jid}_3" TimeLimit=1
    wait_jobs 600 "$jid,$mid"
    expect_state "$jid" 1 COMPLETED 0:0
    expect_state "$jid" 2 CANCELLED '*' 
    expect_state "$jid" 3 TIMEOUT '*' 
    expect_state "$jid" 4 COMPLETED 0:0
    expect_log "$d/logs/shard-${jid}_2.log" "CANCELLED"
    expect_log "$d/logs/shard-${jid}_3.log" "DUE TO TIME LIMIT"
    # the merge after the faults refuses: shards 2 and 3 are unfinished
    expect_state "$mid" N/A FAILED 1:0
    expect_log "$d/logs/merge-${mid}_4294967294.log" "2 of 4 shards did not finish: 2 3"
    [[ ! -f "$d/out/results.csv" ]] || fail "the merge wrote a partial results.csv"
    finished_runs "$d/out" >"$d/finished-before.txt"
    for i in 2 3; do
      n="$(grep -c "/shard-$i/" "$d/finished-before.txt" || true)"
      [[ "$n" -ge 1 && "$n" -lt 3 ]] || fail "shard $i: expected 1 or 2 of its 3 runs finished before the resubmission, got $n"
    done
    echo "finished before the resubmission: $(wc -l <"$d/finished-before.txt") of 12 runs"
    # the same array again (with room in the time limit), then the merge
    jid2="$(submit "$d/logs" shard --array=1-4 --cpus-per-task=1 --time=10 "$sbatch_script" "$d/faults.yaml" "$d/out")"
    mid2="$(submit "$d/logs" merge --dependency="afterany:$jid2" --cpus-per-task=1 --time=5 \
      "$sbatch_script" --merge "$d/out" 4)"
    wait_jobs 600 "$jid2,$mid2"
    for i in 1 2 3 4; do expect_state "$jid2" "$i" COMPLETED 0:0; done
    expect_state "$mid2" N/A COMPLETED 0:0
    expect_log "$d/logs/shard-${jid2}_1.log" "sweep: resuming, 3 of 3 runs already done"
    # every run that had finished is still there, untouched (same bytes, same mtime: not rerun)
    while read -r path sum mtime; do
      now_line="$(finished_runs "$d/out" | grep -F "$path ")" || fail "$path: lost by the resubmission"
      [[ "$now_line" == "$path $sum $mtime" ]] || fail "$path was rewritten by the resubmission: $now_line"
    done <"$d/finished-before.txt"
    cmp "$d/single/results.csv" "$d/out/results.csv" ||
      { diff "$d/single/results.csv" "$d/out/results.csv" >&2 || true; fail "the merged results.csv after the faults differs from --jobs 2"; }
    n="$(ok_rows "$d/out/results.csv")"
    [[ "$n" == 12 ]] || fail "expected 12 ok runs after the resubmission, got $n"
    ;;

  bad-input)
    use_cluster
    d="$state/bad"
    rm -rf "$d"
    mkdir -p "$d"
    d="$(realpath "$d")"
    write_sweep "$d/tiny.yaml" slurm_tiny '{key: stack.controller.k_distance, values: ["2.0", "3.0"]}'
    write_sweep "$d/other.yaml" slurm_other '{key: stack.controller.k_distance, values: ["4.0", "5.0"]}'
    sed -i 's/^set: \[/set: ["duration_s=0.3", /' "$d/tiny.yaml" "$d/other.yaml"
    # arrays that are not 1-N
    j0="$(submit "$d/logs" zero --array=0-1 --cpus-per-task=1 --time=5 "$sbatch_script" "$d/tiny.yaml" "$d/out0")"
    js="$(submit "$d/logs" step --array=1-5:2 --cpus-per-task=1 --time=5 "$sbatch_script" "$d/tiny.yaml" "$d/outs")"
    # a shard folder that another sweep wrote (by hand, no Slurm marker)
    "$exe" sweep "$d/other.yaml" --shard 1/2 --jobs 1 --out "$d/out/shard-1" 2>"$d/other.log" ||
      { cat "$d/other.log" >&2; fail "the other sweep failed"; }
    jf="$(submit "$d/logs" foreign --array=1-2 --cpus-per-task=1 --time=5 "$sbatch_script" "$d/tiny.yaml" "$d/out")"
    mf="$(submit "$d/logs" merge --dependency="afterany:$jf" --cpus-per-task=1 --time=5 \
      "$sbatch_script" --merge "$d/out" 2)"
    wait_jobs 300 "$j0,$js,$jf,$mf"
    for i in 0 1; do expect_state "$j0" "$i" FAILED 2:0; done
    expect_log "$d/logs/zero-${j0}_0.log" "sweep-slurm: error: the array must be 1-N (--array=1-2"
    for i in 1 3 5; do expect_state "$js" "$i" FAILED 2:0; done
    expect_log "$d/logs/step-${js}_3.log" "got task ids 1..5, 3 tasks, step 2"
    [[ ! -e "$d/out0/shard-0" && ! -e "$d/outs/shard-1" ]] || fail "a rejected array wrote a shard folder"
    expect_state "$jf" 1 FAILED 2:0
    expect_log "$d/logs/foreign-${jf}_1.log" "is another sweep"
    expect_log "$d/logs/foreign-${jf}_1.log" "sweep-slurm: error: shard 1/2 failed (aurigasim exit 2"
    expect_state "$jf" 2 COMPLETED 0:0
    expect_state "$mf" N/A FAILED 1:0
    expect_log "$d/logs/merge-${mf}_4294967294.log" "1 of 2 shards did not finish: 1"
    [[ ! -f "$d/out/results.csv" ]] || fail "the merge wrote a partial results.csv"
    # the other sweep into the folder whose marker names tiny.yaml; tiny.yaml cut into 3 shards
    jo="$(submit "$d/logs" othersweep --array=1-2 --cpus-per-task=1 --time=5 "$sbatch_script" "$d/other.yaml" "$d/out")"
    jn="$(submit "$d/logs" reshard --array=1-3 --cpus-per-task=1 --time=5 "$sbatch_script" "$d/tiny.yaml" "$d/out")"
    wait_jobs 300 "$jo,$jn"
    for i in 1 2; do expect_state "$jo" "$i" FAILED 2:0; done
    expect_log "$d/logs/othersweep-${jo}_2.log" "/out holds another sweep: $d/out/slurm-array.txt names $d/tiny.yaml"
    for i in 1 2 3; do expect_state "$jn" "$i" FAILED 2:0; done
    expect_log "$d/logs/reshard-${jn}_3.log" "was cut into 2 shards by array job $jf"
    # the merge of the wrong size
    mw="$(submit "$d/logs" mergesize --cpus-per-task=1 --time=5 "$sbatch_script" --merge "$d/out" 3)"
    wait_jobs 120 "$mw"
    expect_state "$mw" N/A FAILED 2:0
    expect_log "$d/logs/mergesize-${mw}_4294967294.log" "was cut into 2 shards (--array=1-2), not 3"
    ;;

  not-shared)
    # an output folder on node-local storage: every job has its own /tmp (job_container/tmpfs),
    # as every node of a real cluster has its own; the tasks run, the merge sees nothing of them
    use_cluster
    if [[ "$private_tmp" != 1 ]]; then
      # not a fault of the cluster (root is needed, and the tree must live outside /tmp): a plain skip
      echo "SKIP: the cluster has no private /tmp per job (needs root and a tree outside /tmp): cannot make a non-shared folder on one node" >&2
      exit 77
    fi
    d="$state/not-shared"
    rm -rf "$d"
    mkdir -p "$d"
    d="$(realpath "$d")"
    write_sweep "$d/tiny.yaml" slurm_tiny '{key: stack.controller.k_distance, values: ["2.0", "3.0"]}'
    sed -i 's/^set: \[/set: ["duration_s=0.3", /' "$d/tiny.yaml"
    out="/tmp/aurigasim-slurm-not-shared/out"
    # %1: one task at a time, so task 2 starts after task 1 completed (and wrote the marker)
    jid="$(submit "$d/logs" shard --array=1-2%1 --cpus-per-task=1 --time=5 "$sbatch_script" "$d/tiny.yaml" "$out")"
    mid="$(submit "$d/logs" merge --dependency="afterany:$jid" --cpus-per-task=1 --time=5 \
      "$sbatch_script" --merge "$out" 2)"
    wait_jobs 300 "$jid,$mid"
    expect_state "$jid" 1 COMPLETED 0:0
    expect_state "$jid" 2 FAILED 2:0
    expect_log "$d/logs/shard-${jid}_2.log" "$out/slurm-array.txt: missing on"
    expect_log "$d/logs/shard-${jid}_2.log" "though task 1 on"
    expect_log "$d/logs/shard-${jid}_2.log" "is not on a file system shared between the nodes"
    expect_state "$mid" N/A FAILED 2:0
    expect_log "$d/logs/merge-${mid}_4294967294.log" "$out/slurm-array.txt: missing on"
    expect_log "$d/logs/merge-${mid}_4294967294.log" "is not on a file system shared between the nodes"
    [[ ! -e "$out" ]] || fail "$out exists outside the jobs: /tmp was not private"
    ;;

  *) fail "unknown case $case_name" ;;
esac
echo "PASS: $case_name"
