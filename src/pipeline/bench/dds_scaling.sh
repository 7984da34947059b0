#!/usr/bin/env bash
# Benchmark (not a test) of the DDS components (issue 8): evaluated candidates per second with 1, 2
# and 4 grasp_evaluator processes, against the in-process pipeline (`plan -j N`) on the same object.
# Usage: src/pipeline/bench/dds_scaling.sh [OBJECT] [RESOLUTION] [DOMAIN] [REPEATS]
# Needs `medial_grasp` on PATH (source install/setup.bash). Loopback only.
#
# Evaluation time over DDS is the collector's span from the candidates' arrival to the last
# outcome (the result's timing_s.evaluation): it includes each evaluator's object load, the wait for
# the peers' announcements, messaging and waiting for the slowest worker. Discovery and the
# stages before evaluation are excluded (they are not evaluation throughput); the request's wall
# time is shown too. Each configuration runs REPEATS plans and requests (default 3, alternating, on
# the same server processes) and reports the best of each, then every run and the median of the
# pairwise DDS/plan ratios (the machine is shared: single runs vary by 2x). DDS overhead = best DDS
# evaluation time / best in-process evaluation time - 1 at the same parallelism; scaling =
# rate(N) / (N x rate(1)). CPU seconds per request (plan process; or every component process and
# the client) do not depend on the machine's load: their ratio is the DDS overhead in CPU. Domains DOMAIN..DOMAIN+2 (at most 230: ports overflow above 232).
set -euo pipefail
object=${1:-salt_can}
resolution=${2:-0.02}
domain=${3:-200}
repeats=${4:-3}
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
opts="--resolution $resolution --seed 1"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
best() { python3 -c "import sys; print(min(float(x) for x in sys.argv[1:]))" "$@"; }
median() { python3 -c "import statistics,sys; print(round(statistics.median(float(x) for x in sys.argv[1:]), 3))" "$@"; }
# CPU seconds (user + system) the processes $@ have used so far.
cpu_of() { python3 -c "
import os,sys
t=0
for p in sys.argv[1:]:
    f=open('/proc/%s/stat'%p).read().rsplit(')',1)[1].split()
    t+=int(f[11])+int(f[12])
print(t/os.sysconf('SC_CLK_TCK'))" "$@"; }

echo "object $object, resolution $resolution m, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), best of $repeats"
printf '%-7s %6s %11s %11s %11s %11s %9s %9s %9s\n' workers cands plan_eval_s plan_cand/s dds_eval_s dds_cand/s scaling overhead dds_wall_s
rate1=""
for n in 1 2 4; do
  medial_grasp serve --components surface_sampler,medial_analyzer --localhost --domain "$domain" > "$work/p.log" 2>&1 &
  pids=($!)
  for ((k = 0; k < n; ++k)); do
    medial_grasp serve --components grasp_evaluator --instance "e$k" --localhost --domain "$domain" > "$work/e$k.log" 2>&1 &
    pids+=($!)
  done
  # plan and request alternate, so that both see the same (shared, fluctuating) load.
  plan_evals=()
  dds_evals=()
  walls=()
  ratios=()
  plan_cpus=()
  dds_cpus=()
  for ((r = 0; r < repeats; ++r)); do
    /usr/bin/time -f "%U %S" -o "$work/plan.cpu" medial_grasp plan "$object" $opts -j "$n" -q --out "$work/plan.json" > /dev/null 2>&1
    cands=$(json "$work/plan.json" "d['counts']['candidates']")
    plan_evals+=("$(json "$work/plan.json" "d['timing_s']['evaluation']")")
    plan_cpus+=("$(awk '{print $1 + $2}' "$work/plan.cpu")")
    cpu0=$(cpu_of "${pids[@]}")
    start=$(date +%s.%N)
    /usr/bin/time -f "%U %S" -o "$work/request.cpu" \
      medial_grasp request "$object" $opts --workers "$n" --localhost --domain "$domain" --timeout 600 -q --out "$work/dds.json"
    end=$(date +%s.%N)
    dds_cpus+=("$(python3 -c "print($(cpu_of "${pids[@]}") - $cpu0 + $(awk '{print $1 + $2}' "$work/request.cpu"))")")
    [ "$(json "$work/dds.json" "d['counts']['candidates']")" = "$cands" ] || { echo "candidate counts differ" >&2; exit 1; }
    dds_evals+=("$(json "$work/dds.json" "d['timing_s']['evaluation']")")
    walls+=("$(python3 -c "print($end - $start)")")
    ratios+=("$(python3 -c "print(${dds_evals[-1]} / ${plan_evals[-1]})")")
  done
  kill -INT "${pids[@]}"; wait "${pids[@]}" 2>/dev/null || true
  plan_eval=$(best "${plan_evals[@]}")
  dds_eval=$(best "${dds_evals[@]}")
  rate=$(python3 -c "print($cands / $dds_eval)")
  [ -n "$rate1" ] || rate1=$rate
  printf '%-7s %6s %11.3f %11.2f %11.3f %11.2f %9.2f %8.1f%% %9.2f\n' "$n" "$cands" "$plan_eval" \
    "$(python3 -c "print($cands / $plan_eval)")" "$dds_eval" "$rate" \
    "$(python3 -c "print($rate / ($n * $rate1))")" "$(python3 -c "print(100 * ($dds_eval / $plan_eval - 1))")" \
    "$(best "${walls[@]}")"
  echo "        all runs: plan ${plan_evals[*]} s; dds ${dds_evals[*]} s; dds/plan median $(median "${ratios[@]}")"
  echo "        CPU per request (all processes, user+sys): plan median $(median "${plan_cpus[@]}") s, dds median $(median "${dds_cpus[@]}") s"
  domain=$((domain + 1))
done
