#!/usr/bin/env bash
# bench_modal.sh BIN_DIR — root locus of a 50-DOF model over 200 speeds:
# rtq-modal --speeds against scipy.linalg.eig, side by side.
#
# Model: the 5-car train of gen_train.py (50 DOF, 100 states, creep forces
# at 20 wheelsets, so C depends on v). scipy gets M, K and C(v) = C0 + C1/v
# from `rtq-modal --matrices` at two speeds and computes the eigenvalues
# only (as rtq-modal --speeds does); the script checks that both loci agree
# (relative 1e-8) before printing the times. Both sides are timed in CPU
# seconds (user + system; the machine is shared, so wall time measures the
# neighbours too), rtq's for the whole process, scipy's for its loop alone
# with OpenBLAS on one thread (as rtq runs it); wall times are printed
# beside. Best of RTQ_REPEAT (default 4 x REPEAT) runs of rtq-modal, whose
# 0.05-0.1 s move by 10-25 % with what the neighbours do, and of REPEAT
# (default 5) runs of scipy's loop (0.5 s, steadier). Target: rtq-modal
# under 1 s and >= 5x scipy (issue 18).
set -euo pipefail

if [ $# -ne 1 ] || [ ! -x "$1/rtq-modal" ]; then
    echo "usage: bench_modal.sh BIN_DIR   (directory holding rtq-modal)" >&2
    exit 2
fi
bin=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
CARS=${CARS:-5}
REPEAT=${REPEAT:-5}
RTQ_REPEAT=${RTQ_REPEAT:-$((4 * REPEAT))}
. "$here/lib.sh"
bench_need_python bench_modal.sh numpy scipy
bench_tmpdir bench-modal

"$PY" "$here/gen_train.py" "$CARS" -o "$tmp/train.json"
"$bin/rtq-modal" --matrices --speed 10 "$tmp/train.json" > "$tmp/m1.txt"
"$bin/rtq-modal" --matrices --speed 40 "$tmp/train.json" > "$tmp/m2.txt"
ndof=$(sed -n 's/^#@matrices.n=//p' "$tmp/m1.txt")

# best_run VAR_WALL VAR_CPU CMD...: best wall and CPU (user + system) seconds
# of RTQ_REPEAT runs of CMD, stdout to $tmp/out (vehicle_numpy.py run: rusage)
best_run() {
    local -n bw=$1 bc=$2
    shift 2
    read -r bw bc < <(REPS=$RTQ_REPEAT "$PY" "$here/vehicle_numpy.py" run "$tmp/out" "$@")
}
load0=$(cut -d' ' -f1-3 /proc/loadavg)
best_run wall cpu "$bin/rtq-modal" --binary --speeds 0.5:100:0.5 "$tmp/train.json"
mv "$tmp/out" "$tmp/locus.bin"
read -r secs diff pcpu < <(OPENBLAS_NUM_THREADS=1 REPS=$REPEAT "$PY" "$here/vehicle_numpy.py" \
                           locus "$tmp/m1.txt" "$tmp/m2.txt" 10 40 0.5 0.5 200 "$tmp/locus.bin")
if ! awk -v d="$diff" 'BEGIN { exit !(d < 1e-8) }'; then
    echo "bench_modal.sh: error: rtq-modal and scipy differ (max relative $diff)" >&2
    exit 1
fi

echo "root locus, $ndof DOF ($((2 * ndof)) states), 200 speeds, eigenvalues only"
echo "load average before: $load0, after: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-40s %9s %9s\n' "implementation (best of N)" "CPU s" "wall s"
printf '%-40s %9.3f %9.3f  (target < 1)\n' "rtq-modal --speeds, process, N=$RTQ_REPEAT" "$cpu" "$wall"
printf '%-40s %9.3f %9.3f\n' "scipy.linalg.eig per speed, N=$REPEAT" "$pcpu" "$secs"
printf '%-40s %9s\n' "max relative difference" "$diff"
ratio=$(awk -v r="$cpu" -v a="$pcpu" 'BEGIN { printf "%.1f", a / r }')
awk -v r="$wall" -v a="$secs" -v c="$ratio" 'BEGIN {
    printf "%-40s %9s %9.1f\n", "speed-up vs scipy:", c, a / r }'
bench_record "root locus, ${ndof} DOF, 200 speeds" "scipy.linalg.eig" "$cpu" "$pcpu" "CPU s" \
    "$ratio" 5
