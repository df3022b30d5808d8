#!/usr/bin/env bash
# bench_frf.sh BIN_DIR — FRFs of a 50-DOF model at 4096 frequencies: rtq-frf
# against numpy.linalg.solve per frequency (and stacked), side by side.
#
# The model is a 5-car train (gen_train.py: 50 DOF, 20 wheelsets with creep
# forces, 80 track inputs). numpy solves the same M, C, K, Bk, Bc, exported
# by `rtq-modal --matrices`, with the same wheelbase delays; the script
# checks that both give the same FRFs (relative 1e-9) before it prints the
# times. Both sides are timed in CPU seconds (user + system; the machine is
# shared, so wall time measures the neighbours too), rtq's for the whole
# process, numpy's for its loop alone with OpenBLAS on one thread (as rtq
# runs it; a 50 x 50 solve gains nothing from threads), best of REPEAT;
# wall times are printed beside, numpy's with its default threads too.
# REPEAT is 10 (5 until the rtq side fell to ~25 ms, where a neighbour's
# burst moves one run by 20 %; the best of 10 is steadier, both sides).
# Target: rtq-frf under 0.2 s and >= 10x numpy per frequency (issue 18).
set -euo pipefail

if [ $# -ne 1 ] || [ ! -x "$1/rtq-frf" ] || [ ! -x "$1/rtq-modal" ]; then
    echo "usage: bench_frf.sh BIN_DIR   (directory holding rtq-frf and rtq-modal)" >&2
    exit 2
fi
bin=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
CARS=${CARS:-5}
REPEAT=${REPEAT:-10}
. "$here/lib.sh"
bench_need_python bench_frf.sh numpy scipy
bench_tmpdir bench-frf

"$PY" "$here/gen_train.py" "$CARS" -o "$tmp/train.json"
ndof=$("$bin/rtq-modal" --matrices "$tmp/train.json" | sed -n 's/^#@matrices.n=//p')
grid=0.01:40.96:0.01     # 4096 frequencies

# best_run VAR_WALL VAR_CPU CMD...: best wall and CPU (user + system) seconds
# of REPEAT runs of CMD, stdout to $tmp/out (vehicle_numpy.py run: rusage)
best_run() {
    local -n bw=$1 bc=$2
    shift 2
    read -r bw bc < <(REPS=$REPEAT "$PY" "$here/vehicle_numpy.py" run "$tmp/out" "$@")
}
best_run wall_txt cpu_txt "$bin/rtq-frf" --reim --freqs "$grid" "$tmp/train.json"
best_run wall cpu "$bin/rtq-frf" --reim --binary --freqs "$grid" "$tmp/train.json"
mv "$tmp/out" "$tmp/frf.bin"
"$bin/rtq-modal" --matrices "$tmp/train.json" > "$tmp/matrices.txt"
numpy() {
    REPS=$REPEAT "$PY" "$here/vehicle_numpy.py" frf "$tmp/matrices.txt" "$tmp/train.json" \
        0.01 40.96 4096 "$tmp/frf.bin"
}
read -r loop stacked diff lcpu < <(OPENBLAS_NUM_THREADS=1 numpy)
read -r loopt stackedt _ _ < <(numpy)
if ! awk -v d="$diff" 'BEGIN { exit !(d < 1e-9) }'; then
    echo "bench_frf.sh: error: rtq-frf and numpy differ (max relative $diff)" >&2
    exit 1
fi

echo "FRF, $ndof DOF, 4096 frequencies, level and align inputs, all outputs"
printf '%-44s %8s %8s\n' "implementation (best of $REPEAT)" "CPU s" "wall s"
printf '%-44s %8.3f %8.3f  (target < 0.2)\n' "rtq-frf --binary (whole process)" "$cpu" "$wall"
printf '%-44s %8.3f %8.3f\n' "rtq-frf, text output (whole process)" "$cpu_txt" "$wall_txt"
printf '%-44s %8.3f %8.3f\n' "numpy.linalg.solve per frequency, 1 thread" "$lcpu" "$loop"
printf '%-44s %8s %8.3f\n' "numpy.linalg.solve per frequency, threads" "" "$loopt"
printf '%-44s %8s %8.3f\n' "numpy.linalg.solve stacked, 1 thread" "" "$stacked"
printf '%-44s %8s %8.3f\n' "numpy.linalg.solve stacked, threads" "" "$stackedt"
printf '%-44s %8s\n' "max relative difference" "$diff"
ratio=$(awk -v r="$cpu" -v a="$lcpu" 'BEGIN { printf "%.1f", a / r }')
awk -v r="$wall" -v a="$loop" -v b="$loopt" -v c="$ratio" 'BEGIN {
    printf "%-44s %8s %8.1f\n", "speed-up vs numpy per frequency (1 thread):", c, a / r
    printf "%-44s %8s %8.1f\n", "speed-up vs numpy per frequency (threads):", "", b / r }'
bench_record "FRF, ${ndof} DOF x 4096 f" "numpy.linalg.solve" "$cpu" "$lcpu" "CPU s" "$ratio" 10
