#!/usr/bin/env bash
# scripts/slurm_bench.sh end to end on a one-node Slurm cluster that this
# test starts on 127.0.0.1 (slurmctld + slurmd from Debian, auth/none,
# proctrack/linuxproc, task/none; state, spool, pid and log files in a temp
# dir) and stops again (scontrol shutdown, then by PID): the benchmark
# scenes as 4 shards, merged by the dependent job; the merged summary must
# equal the unsharded bench's exactly: the test runs that unsharded bench
# itself (while the shards run) and also compares with reports/baseline.json
# when the binary runs the baseline's completion estimator (a build without
# LibTorch, such as scripts/sanitize.sh's, runs the ellipse instead).
#   slurm_bench_test.sh PUSHVIEW_BIN REPO_DIR
set -euo pipefail
pushview="$(readlink -f "$1")"
repo="$(readlink -f "$2")"
PY=/usr/bin/python3
for b in slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$b" >/dev/null || { echo "FAIL: $b not installed (scripts/setup.sh lists slurmctld slurmd slurm-client)"; exit 1; }
done

tmp="$(mktemp -d /tmp/pushview_slurm.XXXXXX)"
ctld_pid="" slurmd_pid=""
cleanup() {
  local rc=$?
  if [[ -n "$ctld_pid" ]] && kill -0 "$ctld_pid" 2>/dev/null; then
    scontrol shutdown >/dev/null 2>&1 || true
    for _ in $(seq 50); do kill -0 "$ctld_pid" 2>/dev/null || break; sleep 0.1; done
  fi
  for p in $slurmd_pid $ctld_pid; do kill -0 "$p" 2>/dev/null && kill -TERM "$p" 2>/dev/null; done
  sleep 0.3
  for p in $slurmd_pid $ctld_pid; do kill -0 "$p" 2>/dev/null && kill -KILL "$p" 2>/dev/null; done
  if [[ $rc -ne 0 ]]; then
    echo "--- slurmctld.log"; tail -20 "$tmp/slurmctld.log" 2>/dev/null || true
    echo "--- slurmd.log"; tail -20 "$tmp/slurmd.log" 2>/dev/null || true
    for f in "$tmp"/out/shards/*.log "$tmp"/out/*.log; do [[ -f "$f" ]] && { echo "--- $f"; tail -5 "$f"; }; done
  fi
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

read -r port_ctld port_d < <($PY -c '
import socket
s=[socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1",0))
print(*[x.getsockname()[1] for x in s])')
mkdir -p "$tmp/state" "$tmp/spool"
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=pushviewtest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$port_ctld
SlurmdPort=$port_d
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0,sched_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.out" 2>&1 &
ctld_pid=$!
slurmd -D -N localhost -f "$SLURM_CONF" >"$tmp/slurmd.out" 2>&1 &
slurmd_pid=$!
for _ in $(seq 100); do
  state="$(sinfo -h -n localhost -o %T 2>/dev/null || true)"
  [[ "$state" == idle* ]] && break
  sleep 0.1
done
[[ "$state" == idle* ]] || fail "the Slurm node did not come up (state: ${state:-none})"

cd "$repo"  # the default U-Net weights are models/unet.pt, relative to here
jobs_out="$(bash scripts/slurm_bench.sh --scenes benchmarks/scenes --out "$tmp/out" --shards 4 --pushview "$pushview" \
  -- --cpus-per-task=1)"
echo "$jobs_out"
array_job="$(awk '$1=="array_job"{print $2}' <<<"$jobs_out")"
merge_job="$(awk '$1=="merge_job"{print $2}' <<<"$jobs_out")"
[[ "$array_job" =~ ^[0-9]+$ && "$merge_job" =~ ^[0-9]+$ ]] || fail "no job ids printed"

"$pushview" bench --scenes benchmarks/scenes --out "$tmp/unsharded" --no-report --quiet >/dev/null 2>&1 ||
  fail "the unsharded bench failed"

for _ in $(seq 600); do  # 60 s at most
  [[ -z "$(squeue -h -j "$array_job,$merge_job" 2>/dev/null)" ]] && break
  sleep 0.1
done
[[ -z "$(squeue -h -j "$array_job,$merge_job" 2>/dev/null)" ]] && [[ -f "$tmp/out/metrics.json" ]] ||
  fail "the merge job did not write $tmp/out/metrics.json"
for i in 1 2 3 4; do [[ -f "$tmp/out/shards/$i/metrics.json" ]] || fail "shard $i wrote no metrics.json"; done
[[ -f "$tmp/out/report.html" && -f "$tmp/out/metrics.csv" ]] || fail "the merge wrote no report.html or metrics.csv"

$PY - "$tmp/out/metrics.json" "$tmp/unsharded/metrics.json" reports/baseline.json <<'PY'
import glob, json, sys
merged = json.load(open(sys.argv[1]))
expected = len(glob.glob("benchmarks/scenes/*/scene.json"))
assert merged["scenes_total"] == expected, (merged["scenes_total"], expected)
assert "shard" not in merged, "the merged metrics.json still has a shard record"
refs = [sys.argv[2]]
baseline = json.load(open(sys.argv[3]))
if merged["estimators"][0]["name"] == baseline.get("completion"):
    refs.append(sys.argv[3])
else:
    print(f"{sys.argv[3]} is for the {baseline.get('completion')} completion; this build ran "
          f"{merged['estimators'][0]['name']}: compared with the unsharded run only")
for ref in refs:
    want = json.load(open(ref))["summary"]
    got = merged["summary"]
    if got != want:
        sys.exit(f"FAIL: merged summary differs from {ref}:\n  merged {got}\n  {ref} {want}")
    print(f"merged summary == {ref} summary (exactly)")
PY

scontrol shutdown >/dev/null
for _ in $(seq 50); do kill -0 "$ctld_pid" 2>/dev/null || kill -0 "$slurmd_pid" 2>/dev/null || break; sleep 0.1; done
echo "PASS"
