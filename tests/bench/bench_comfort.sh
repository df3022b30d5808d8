#!/usr/bin/env bash
# bench_comfort.sh BIN_DIR — rtq-comfort against scipy, side by side.
#
#  1. time-domain weighting of N samples (default 1e7, one axis, 500 Hz):
#     rtq-comfort --weighting en12299-wb --apply --binary  vs  scipy.signal
#     sosfilt of the bilinear transform of the same analogue filter
#     (bench_comfort.py weight), both file to file;
#  2. EN 12299 N_MV plus C_C(t) over HOURS (default 1) of three-axis
#     acceleration at 500 Hz (target: under 2 s, at least 5x faster than
#     scipy lfilter on the bilinear filters). Both sides read the same binary
#     stream (numpy: fromfile after the header) and write the same output: the
#     N_MV values per 5 min and C_C(t) as a binary stream with one row every
#     CC_STEP seconds (default: every sample, 1.8e6 rows x 4 columns per hour;
#     CC_STEP=1 gives one row a second). rtq does it as a user would, with two
#     commands (--index en12299, --index cc), so it reads and weights the
#     record twice; bench_comfort.py nmvcc does both in one pass.
# Every time is the best of REPS runs (default 9), in wall seconds and in
# CPU seconds (user + system from the child's rusage, to the microsecond:
# bench_best in lib.sh; the machine is shared, so wall time measures the
# neighbours too), every run writing a new output file; the load average is printed before and after, the
# python + scipy start-up time for reference. The CPU-time ratio of N_MV +
# C_C is the "N_MV + C_C" row of the make bench summary (target 8, issue 18).
# Max RSS of rtq-comfort is printed too (bounded: it reads in blocks).
# Quick run: N=1000000 HOURS=0.1 REPS=1 bench_comfort.sh BIN.
set -euo pipefail

if [ $# -ne 1 ] || [ ! -x "$1/rtq-comfort" ]; then
    echo "usage: bench_comfort.sh BIN_DIR   (directory holding rtq-comfort)" >&2
    exit 2
fi
bin=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
N=${N:-10000000}
HOURS=${HOURS:-1}
REPS=${REPS:-9}
CC_STEP=${CC_STEP:-}
. "$here/lib.sh"
bench_need_python bench_comfort.sh numpy scipy.signal
bench_need_time bench_comfort.sh
bench_tmpdir bench-comfort

best() {    # OUT CMD...: secs, cpu = the fastest of REPS runs (rusage), rss_mb one more run's
    local out=$1 m
    shift
    RM="$tmp/*.out.bin" bench_best "$out" "$@"
    secs=$(awk -v w="$wall" 'BEGIN { printf "%.3f", w }') cpu=$(awk -v c="$cpu" 'BEGIN { printf "%.4f", c }')
    rm -f "$tmp"/*.out.bin
    /usr/bin/time -f "%M" -o "$tmp/rss" "$@" > "$out"
    m=$(cat "$tmp/rss")
    rss_mb=$(awk -v a="$m" 'BEGIN { printf "%.1f", a / 1024 }')
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", (a > 0 ? b / a : 0) }'; }
load() { cut -d' ' -f1-3 /proc/loadavg; }
data_rows() {   # FILE: rows of 4 float64 after the #@end line of a binary stream
    local head
    head=$(grep -a -b -m1 '^#@end$' "$1" | cut -d: -f1)
    echo $((($(stat -c %s "$1") - head - 6) / 32))
}

echo "load average before: $(load)   ($(nproc) CPUs, best of $REPS runs)"
echo "generating $N samples (1 axis) and $HOURS h x 3 axes at 500 Hz in $tmp"
"$PY" "$here/bench_comfort.py" gen "$N" 2 500 "$tmp/one.bin"
rows=$(awk -v h="$HOURS" 'BEGIN { printf "%d", h * 3600 * 500 }')
"$PY" "$here/bench_comfort.py" gen "$rows" 4 500 "$tmp/three.bin"

best /dev/null "$bin/rtq-comfort" --weighting en12299-wb --apply --binary -o "$tmp/w.out.bin" "$tmp/one.bin"
w_rtq=$secs w_rtq_cpu=$cpu w_rss=$rss_mb
best "$tmp/w_py.txt" "$PY" "$here/bench_comfort.py" weight en12299-wb "$tmp/one.bin" "$tmp/w.out.bin"
w_py=$secs w_py_cpu=$cpu
rm -f "$tmp/one.bin" "$tmp"/*.out.bin

step=()
[ -n "$CC_STEP" ] && step=(--step "$CC_STEP")
best "$tmp/nmv.rtq" "$bin/rtq-comfort" --index en12299 --x ax --y ay --z az "$tmp/three.bin"
n_secs=$secs n_cpu=$cpu n_rss=$rss_mb
best /dev/null "$bin/rtq-comfort" --index cc --x ax --y ay --z az "${step[@]}" --binary \
    -o "$tmp/cc_rtq.out.bin" "$tmp/three.bin"
c_secs=$secs c_cpu=$cpu c_rss=$rss_mb
cp "$tmp/cc_rtq.out.bin" "$tmp/cc_rtq.bin"
e_rtq=$(awk -v a="$n_secs" -v b="$c_secs" 'BEGIN { printf "%.3f", a + b }')
e_rtq_cpu=$(awk -v a="$n_cpu" -v b="$c_cpu" 'BEGIN { printf "%.4f", a + b }')
best "$tmp/nmv_py.txt" "$PY" "$here/bench_comfort.py" nmvcc "$tmp/three.bin" \
    "$tmp/cc_py.out.bin" "${CC_STEP:-0}"
e_py=$secs e_py_cpu=$cpu
cp "$tmp/cc_py.out.bin" "$tmp/cc_py.bin"
best /dev/null "$PY" -c 'import numpy, scipy.signal'
py_start=$secs py_start_cpu=$cpu

r_rows=$(data_rows "$tmp/cc_rtq.bin")
p_rows=$(data_rows "$tmp/cc_py.bin")
if [ "$r_rows" != "$p_rows" ]; then
    echo "bench_comfort.sh: error: C_C rows differ: rtq $r_rows, scipy $p_rows" >&2
    exit 1
fi

echo
printf '%-52s %8s %8s %8s %8s %9s\n' "step (wall s, CPU s)" "rtq" "scipy" "rtq CPU" "scipy CPU" "rtq RSS MB"
printf '%-52s %8s %8s %8s %8s %9s\n' "weighting en12299-wb, $N samples (apply vs sosfilt)" "$w_rtq" "$w_py" "$w_rtq_cpu" "$w_py_cpu" "$w_rss"
printf '%-52s %8s %8s %8s %8s %9s\n' "N_MV + C_C(t), $HOURS h x 3 axes at 500 Hz" "$e_rtq" "$e_py" "$e_rtq_cpu" "$e_py_cpu" "$(awk -v a="$n_rss" -v b="$c_rss" 'BEGIN { print (a > b ? a : b) }')"
printf '%-52s %8s %8s %8s\n' "  of which rtq N_MV (--index en12299)" "$n_secs" "" "$n_cpu"
printf '%-52s %8s %8s %8s\n' "  of which rtq C_C (--index cc, $r_rows rows binary)" "$c_secs" "" "$c_cpu"
printf '%-52s %8s %8s %8s %8s\n' "  python start-up (import numpy, scipy.signal)" "" "$py_start" "" "$py_start_cpu"
echo
echo "N_MV per 5 min, rtq:   $(awk '!/^#/ { printf "%.6f ", $5 }' "$tmp/nmv.rtq")"
echo "N_MV per 5 min, scipy: $(cat "$tmp/nmv_py.txt")"
echo
e_ratio=$(ratio "$e_rtq_cpu" "$e_py_cpu")
printf '%-44s %8s wall, %s CPU\n' "weighting speed-up, scipy / rtq:" "$(ratio "$w_rtq" "$w_py")" \
    "$(ratio "$w_rtq_cpu" "$w_py_cpu")"
printf '%-44s %8s wall, %s CPU  (target >= 8)\n' "N_MV + C_C speed-up, scipy / rtq:" \
    "$(ratio "$e_rtq" "$e_py")" "$e_ratio"
printf '%-44s %8s  (target < 2)\n' "N_MV + C_C seconds, rtq:" "$e_rtq"
echo "load average after: $(load)"
bench_record "N_MV + C_C" "scipy lfilter script" "$e_rtq_cpu" "$e_py_cpu" "CPU s" "$e_ratio" 8
