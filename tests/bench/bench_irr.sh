#!/usr/bin/env bash
# bench_irr.sh BIN_DIR — rtq-irr synthesis speed against numpy, and memory.
#
#   rtq-irr --method fft, 100 km at dx 0.25 m (400001 rows), four channels
#       (ORE B176 high), binary out to a file     (target < 1 s)
#   irr_numpy.py: the same algorithm in vectorised numpy, same output
#       format                                    (target: rtq >= 8x faster,
#                                                  issue 18; recorded with
#                                                  bench_record)
#   both again writing to /dev/null (generation without the page cache's
#       cost of a 16 MB file, which both pay alike)
#   rtq-irr --method cosine (2048 components), 10 km, for scale
#   rtq-irr 1000 km, binary to /dev/null: max RSS (target < 100 MB)
#   start-up: rtq-irr --help (loading the shared libraries only), rtq-irr
#       100 m (all of the set-up: model, FFTW plans, kernels, one block),
#       and python3 -c 'import numpy', which the numpy side pays as well
# Each timing is the best wall time and the best CPU seconds (user + system,
# rusage) of R runs (default 9); the summary row is the CPU ratio (steadier
# than wall time on a busy machine; numpy's CPU may exceed its wall time:
# OpenBLAS starts threads).
# Quick run: KM=10 bench_irr.sh BIN.
set -euo pipefail

if [ $# -ne 1 ] || [ ! -x "$1/rtq-irr" ]; then
    echo "usage: bench_irr.sh BIN_DIR   (directory holding rtq-irr)" >&2
    exit 2
fi
bin=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
KM=${KM:-100}
BIG_KM=${BIG_KM:-1000}
R=${R:-9}
PY=${PY:-/usr/bin/python3}
if ! "$PY" -c 'import numpy' 2>/dev/null; then
    echo "bench_irr.sh: error: $PY cannot import numpy (apt-get install python3-numpy, or set PY=)" >&2
    exit 2
fi
if [ ! -x /usr/bin/time ]; then
    echo "bench_irr.sh: error: /usr/bin/time is missing (apt-get install time)" >&2
    exit 2
fi
. "$here/lib.sh"
bench_tmpdir bench-irr
len=$((KM * 1000))

# best CMD...: the best wall and the best CPU (user + system) seconds of R
# runs in $secs and $cpu, from the child's rusage to the microsecond
# (bench_best in lib.sh: GNU time's 10 ms steps are a fifth of rtq-irr's
# 50 ms), stdout to /dev/null, every run writing a new -o file; then one more
# run under /usr/bin/time for the max RSS (MB) in $rss_mb.
best() {
    RM="$tmp/*.bin" REPS=$R bench_best /dev/null "$@"
    secs=$(awk -v w="$wall" 'BEGIN { printf "%.3f", w }')
    cpu=$(awk -v c="$cpu" 'BEGIN { printf "%.4f", c }')
    /usr/bin/time -f %M -o "$tmp/rss" "$@" > /dev/null
    rss_mb=$(awk '{ v = $1 } END { printf "%.1f", v / 1024 }' "$tmp/rss")
}

rows=()
row() { rows+=("$(printf '%-44s %8s %8s %10s' "$@")"); }

best "$bin/rtq-irr" --model ore-b176-high --length "$len" --binary -o "$tmp/rtq.bin"
rtq_secs=$secs rtq_cpu=$cpu
row "rtq-irr fft, $KM km, binary file" "$secs" "$cpu" "$rss_mb"

best "$PY" "$here/irr_numpy.py" "$len" 0.25 "$tmp/np.bin"
np_secs=$secs np_cpu=$cpu
row "numpy overlap-save, $KM km, binary file" "$secs" "$cpu" "$rss_mb"
if [ "$(stat -c %s "$tmp/np.bin")" -lt $((len * 4 * 5 * 8)) ]; then
    echo "bench_irr.sh: error: numpy wrote a short stream" >&2
    exit 1
fi

best "$bin/rtq-irr" --model ore-b176-high --length "$len" --binary -o /dev/null
rtq_null=$secs
row "rtq-irr fft, $KM km, binary to /dev/null" "$secs" "$cpu" "$rss_mb"

best "$PY" "$here/irr_numpy.py" "$len" 0.25 /dev/null
np_null=$secs
row "numpy overlap-save, $KM km, to /dev/null" "$secs" "$cpu" "$rss_mb"

best "$bin/rtq-irr" --model ore-b176-high --length 10000 --method cosine --binary -o "$tmp/cos.bin"
row "rtq-irr cosine 2048 comps, 10 km" "$secs" "$cpu" "$rss_mb"

best "$bin/rtq-irr" --help
row "start-up: rtq-irr --help" "$secs" "$cpu" "$rss_mb"
best "$bin/rtq-irr" --model ore-b176-high --length 100 --binary -o /dev/null
row "start-up: rtq-irr fft, 100 m" "$secs" "$cpu" "$rss_mb"
best "$PY" -c 'import numpy'
row "start-up: python -c 'import numpy'" "$secs" "$cpu" "$rss_mb"

t0=$(date +%s.%N)
/usr/bin/time -f %M -o "$tmp/rss" "$bin/rtq-irr" --model ore-b176-high \
    --length $((BIG_KM * 1000)) --binary > /dev/null
t1=$(date +%s.%N)
big_secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
big_rss=$(awk '{ v = $1 } END { printf "%.1f", v / 1024 }' "$tmp/rss")
row "rtq-irr fft, $BIG_KM km, binary to /dev/null" "$big_secs" "" "$big_rss"

echo
printf '%-44s %8s %8s %10s\n' "step (4 channels, dx 0.25 m)" "seconds" "cpu s" "maxRSS MB"
printf '%s\n' "${rows[@]}"
echo
ratio=$(awk -v a="$np_cpu" -v b="$rtq_cpu" 'BEGIN { printf "%.1f", (b > 0 ? a / b : 0) }')
ratio_wall=$(awk -v a="$np_secs" -v b="$rtq_secs" 'BEGIN { printf "%.1f", (b > 0 ? a / b : 0) }')
printf '%-44s %8s  (target < 1)\n' "rtq-irr $KM km, seconds:" "$rtq_secs"
ratio_null=$(awk -v a="$np_null" -v b="$rtq_null" 'BEGIN { printf "%.1f", (b > 0 ? a / b : 0) }')
printf '%-44s %8s  (target >= 8)\n' "speed-up over numpy, binary file, CPU:" "$ratio"
printf '%-44s %8s\n' "speed-up over numpy, binary file, wall:" "$ratio_wall"
printf '%-44s %8s\n' "speed-up over numpy, /dev/null:" "$ratio_null"
bench_record "rtq-irr fft $KM km" "numpy overlap-save" "$rtq_cpu" "$np_cpu" "CPU s" "$ratio" 8
printf '%-44s %8s  (target < 100)\n' "max RSS over $BIG_KM km, MB:" "$big_rss"
