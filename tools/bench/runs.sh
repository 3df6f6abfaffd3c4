#!/usr/bin/env bash
# Speed of the simulator, as the speed issue's table has it: the real-time
# factors of the baseline descent (closed loop over shm and inproc, open
# loop), median of RUNS runs; the lockstep round trip of `sim latency`; the
# criterion benches of BEM, of one blade element and of the shm link against
# raw iceoryx2; with REALTIME_S, one --realtime 1 run (pinned and SCHED_FIFO
# where permitted). Markdown tables on stdout, the summary table last.
#
#   tools/bench/runs.sh                 # RUNS=5, release build of the workspace
#   RUNS=3 SIM=path/to/sim tools/bench/runs.sh
#   REALTIME_S=20 tools/bench/runs.sh   # also one --realtime 1 run of 20 s of sim
#   BENCHES=0 tools/bench/runs.sh       # without the criterion benches
#
# Wall time is what a user waits for; CPU time (user + sys of the process tree,
# the FSW child included) shows the work done when other programs share the
# cores. On a loaded machine compare CPU times, or use the criterion benches.
set -euo pipefail
cd "$(dirname "$0")/../.."
export IOX2_LOG_LEVEL=${IOX2_LOG_LEVEL:-Error}
RUNS=${RUNS:-5}
SIM=${SIM:-target/release/sim}
SCENARIO=${SCENARIO:-scenarios/baseline.toml}
if [[ -z "${SIM_SKIP_BUILD:-}" ]]; then
    cargo build --release --workspace --quiet
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Median of the numbers given as arguments.
median() {
    printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) print v[(NR + 1) / 2]; else printf "%.6g\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

# A number field of summary.json (first match).
field() {
    grep -o "\"$2\": [-0-9.eE+]*" "$1" | head -n 1 | awk '{ print $2 }'
}

# One case: label, then the extra arguments of `sim run`.
run_case() {
    local label=$1
    shift
    local walls=() cpus=() factors=() sim_s=""
    for ((i = 1; i <= RUNS; i++)); do
        local out="$work/run"
        rm -rf "$out"
        local t0 t1 c0 c1
        t0=$(date +%s.%N)
        c0=$(awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat)
        "$SIM" run "$SCENARIO" --out "$out" --quiet "$@" >/dev/null 2>"$work/stderr" || {
            echo "run failed: $SIM run $SCENARIO $*" >&2
            cat "$work/stderr" >&2
            exit 1
        }
        t1=$(date +%s.%N)
        c1=$(awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat)
        sim_s=$(field "$out/summary.json" sim_time_s)
        walls+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", b - a }')")
        cpus+=("$(awk -v a="$c0" -v b="$c1" -v hz="$(getconf CLK_TCK)" 'BEGIN { printf "%.3f", (b - a) / hz }')")
        factors+=("$(awk -v s="$sim_s" -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", s / (b - a) }')")
    done
    local wall cpu
    wall=$(median "${walls[@]}")
    cpu=$(median "${cpus[@]}")
    local factor
    factor=$(median "${factors[@]}")
    printf '| %s | %.1f | %s | %s | %.0fx | %.0fx |\n' "$label" "$sim_s" "$wall" "$cpu" \
        "$factor" "$(awk -v s="$sim_s" -v c="$cpu" 'BEGIN { print (c > 0 ? s / c : 0) }')"
    echo "$factor" >"$work/factor_$2"
}

# Median time of criterion bench $2 (an exact name) of bench target $1 in
# package $3, in ns (criterion's middle estimate).
bench_ns() {
    cargo bench --quiet -p "$3" --bench "$1" -- --warm-up-time 1 --measurement-time 3 \
        "^$2\$" 2>/dev/null | awk '
        /time:/ {
            gsub(/\[|\]/, "")
            for (i = 1; i <= NF; i++) if ($i == "time:") { v = $(i + 3); u = $(i + 4) }
            f = (u == "ns") ? 1 : (u == "µs" || u == "us") ? 1e3 : (u == "ms") ? 1e6 : (u == "ps") ? 1e-3 : 1e9
            printf "%.6g\n", v * f
        }' | head -n 1
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "runs per case: $RUNS (medians); scenario: $SCENARIO"
echo
echo "| case | sim s | wall s | CPU s | real-time factor (wall) | sim s per CPU s |"
echo "|---|---|---|---|---|---|"
run_case "closed loop, shm, lockstep" --transport shm
run_case "closed loop, inproc, lockstep" --transport inproc
run_case "open loop (--fsw none)" --fsw none
shm_factor=$(cat "$work/factor_shm")
inproc_factor=$(cat "$work/factor_inproc")
open_factor=$(cat "$work/factor_none")
echo
echo "| sim latency (5000 frames) | p50 us | p99 us |"
echo "|---|---|---|"
for transport in shm inproc; do
    for wait in spin hybrid; do
        p50s=() p99s=()
        for ((i = 1; i <= RUNS; i++)); do
            "$SIM" latency --transport "$transport" --wait "$wait" --frames 5000 >"$work/lat" 2>/dev/null
            p50s+=("$(awk '$1 == "p50_us" { print $2 }' "$work/lat")")
            p99s+=("$(awk '$1 == "p99_us" { print $2 }' "$work/lat")")
        done
        echo "| $transport, --wait $wait | $(median "${p50s[@]}") | $(median "${p99s[@]}") |"
    done
done
bem="not run" bet="not run" link="not run"
if [[ "${BENCHES:-1}" != 0 ]]; then
    bem_ns=$(bench_ns rotor_bem rotor_bem/ccblade_rotor_tip_hub_loss sim)
    bet_ns=$(bench_ns blade_element bet_general_none/16x20 sim)
    shm_ns=$(bench_ns latency latency/shm_spin fsw_interface)
    raw_ns=$(bench_ns latency latency/raw_iceoryx2 fsw_interface)
    bem=$(awk -v t="$bem_ns" 'BEGIN { printf "%.2f us per evaluation", t / 1e3 }')
    bet=$(awk -v t="$bet_ns" 'BEGIN { printf "%.1f ns per element (16x20 in %.2f us)", t / 320, t / 1e3 }')
    link=$(awk -v s="$shm_ns" -v r="$raw_ns" 'BEGIN { printf "%.2fx (%.2f us against %.2f us)", s / r, s / 1e3, r / 1e3 }')
fi
realtime="not run (set REALTIME_S)"
if [[ -n "${REALTIME_S:-}" ]]; then
    # Outputs on tmpfs where there is one: under other programs' disk writes a
    # write(2) of the telemetry can block for milliseconds (docs/realtime.md).
    rt_dir=$(mktemp -d -p /dev/shm 2>/dev/null || mktemp -d -p "$work")
    out="$rt_dir/rt"
    rt_args=(--realtime 1 --t-end "$REALTIME_S" --rt-sched)
    if [[ $(nproc) -ge 2 ]]; then
        rt_args+=(--cpus 0,1)
    fi
    "$SIM" run "$SCENARIO" --out "$out" --quiet "${rt_args[@]}" >/dev/null 2>"$work/rt_notes" || true
    frames=$(field "$out/summary.json" frames)
    misses=$(field "$out/summary.json" deadline_misses)
    steps=$(field "$out/summary.json" steps)
    rtt=$(grep -o '"p50": [0-9.]*' "$out/summary.json" | head -n 1 | awk '{ print $2 }')
    share=$(awk -v m="$misses" -v s="$steps" 'BEGIN { printf "%.3f", 100 * m / s }')
    echo
    echo "| --realtime 1 ${rt_args[*]:2}, ${REALTIME_S} s of sim | steps | deadline misses | frames | RTT p50 us |"
    echo "|---|---|---|---|---|"
    echo "| one run | $steps | $misses ($share %) | $frames | $rtt |"
    sed 's/^/    /' "$work/rt_notes"
    realtime="$misses of $steps steps ($share %), RTT p50 $rtt us"
    rm -rf "$rt_dir"
fi
echo
echo "| case | measured | target |"
echo "|---|---|---|"
echo "| closed loop, shm, lockstep (baseline) | ${shm_factor}x real time | >= 800x |"
echo "| same with --transport inproc | ${inproc_factor}x | at least as fast as shm |"
echo "| open loop (--fsw none) | ${open_factor}x | >= 1000x |"
echo "| BEM, rotor_bem/ccblade_rotor_tip_hub_loss | $bem | <= 1.6 us |"
echo "| blade element, bet_general_none | $bet | <= 5 ns |"
echo "| latency/shm_spin over latency/raw_iceoryx2 | $link | <= 1.2x |"
echo "| --realtime 1 deadline misses | $realtime | <= 0.01 % |"
