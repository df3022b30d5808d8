#!/usr/bin/env bash
# bench_filter.sh BIN_DIR — zero-phase 4th-order Butterworth band-pass
# (3..25 m on dx = 0.25 m) of N samples (default 1e7), rtq against
# scipy.signal.sosfiltfilt with the same design (butter(4, ..., 'bandpass',
# output='sos')), side by side in one run:
#   rtq_filter_zero_phase alone (bench_filter.c,     the filter without I/O
#     compiled against the build's librtq.a)     vs  sosfiltfilt alone
#   rtq-filter --band 3:25 --zero-phase --binary     the whole process, binary
#                                                vs  python fromfile +
#                                                    sosfiltfilt + tofile
# Every figure is CPU seconds (user + system, from the child's rusage to the
# microsecond: bench_best in lib.sh; the machine is shared, so wall time
# measures the neighbours too), best of REPS runs (default 9), rtq and the
# peer alternately, each run writing a new file; wall seconds are printed
# for reference. It checks that both results agree (max
# deviation relative to the peak; the library's and the tool's values bit for
# bit) and records two rows of the make bench summary: "zero-phase
# Butterworth" (target 3) and "filter pipeline" (target 8).
# Quick run: N=100000 REPS=1 bench_filter.sh BIN.
set -euo pipefail

if [ $# -ne 1 ] || [ ! -x "$1/rtq-filter" ] || [ ! -f "$1/../lib/librtq.a" ]; then
    echo "usage: bench_filter.sh BIN_DIR   (directory holding rtq-filter, beside lib/librtq.a)" >&2
    exit 2
fi
bin=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
N=${N:-10000000}
REPS=${REPS:-9}
. "$here/lib.sh"
bench_need_python bench_filter.sh numpy scipy.signal
bench_need_time bench_filter.sh

bench_tmpdir bench-filter

echo "generating $N samples (x, z) as a binary stream in $tmp"
"$PY" - "$N" "$tmp/in.bin" <<'EOF'
import sys, numpy as np
n, path = int(sys.argv[1]), sys.argv[2]
rng = np.random.default_rng(1)
x = np.arange(n) * 0.25
z = np.cumsum(rng.standard_normal(n)) * 1e-4 + 1e-3 * np.sin(2 * np.pi * x / 10)
head = ("#@rtq 1\n#@kind=signal\n#@domain=space\n#@columns=x z\n#@units=m m\n"
        "#@dx=0.25\n#@encoding=f64le\n#@end\n").encode()
with open(path, "wb") as f:
    f.write(head)
    np.column_stack([x, z]).astype("<f8").tofile(f)
EOF

cat > "$tmp/scipy_filter.py" <<'EOF'
import sys, time, numpy as np
from scipy import signal
src, dst = sys.argv[1], sys.argv[2]
t0 = time.process_time()
raw = open(src, "rb").read()
end = raw.index(b"#@end\n") + 6
d = np.frombuffer(raw, dtype="<f8", offset=end).reshape(-1, 2)
sos = signal.butter(4, [2 * 0.25 / 25, 2 * 0.25 / 3], "bandpass", output="sos")
t1 = time.process_time()
y = signal.sosfiltfilt(sos, d[:, 1])
t2 = time.process_time()
with open(dst, "wb") as f:
    f.write(raw[:end])
    np.column_stack([d[:, 0], y]).astype("<f8").tofile(f)
t3 = time.process_time()
print("%.3f %.3f" % (t3 - t0, t2 - t1))
EOF


cc -O2 -std=c17 -D_GNU_SOURCE -Wall -Wextra -Werror -I"$src/src/signal" -I"$src/src/util" \
   "$here/bench_filter.c" "$bin/../lib/librtq.a" -lfftw3 -lgsl -lgslcblas -lm \
   -o "$tmp/bench_filter"

# cpu_timed OUT CMD...: one run; sets cpu (user + system s, rusage to the
# microsecond: bench_best) and wall (s)
cpu_timed() {
    REPS=1 bench_best "$@"
}
# rss OUT CMD...: max RSS (MB) of one more run, in rss_mb
rss() {
    local out=$1
    shift
    /usr/bin/time -f %M -o "$tmp/rss" "$@" > "$out"
    rss_mb=$(awk '{ printf "%.1f", $1 / 1024 }' "$tmp/rss")
}
lower() { awk -v a="$1" -v b="$2" 'BEGIN { print (b == "" || a + 0 < b + 0) ? a : b }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }'; }

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)   ($(nproc) CPUs, best of $REPS)"
k_rtq="" r_cpu="" r_wall="" p_cpu="" p_filter="" p_wall=""
for ((i = 0; i < REPS; i++)); do
    "$tmp/bench_filter" "$tmp/in.bin" 1 "$tmp/kernel.f64" > "$tmp/kernel.out"
    read -r k _ < "$tmp/kernel.out"
    k_rtq=$(lower "$k" "$k_rtq")
    rm -f "$tmp/rtq.bin" "$tmp/scipy.bin"       # each run writes a new file
    cpu_timed "$tmp/rtq.bin" "$bin/rtq-filter" --band 3:25 --order 4 --zero-phase --binary "$tmp/in.bin"
    r_cpu=$(lower "$cpu" "$r_cpu") r_wall=$(lower "$wall" "$r_wall")
    cpu_timed "$tmp/scipy.out" "$PY" "$tmp/scipy_filter.py" "$tmp/in.bin" "$tmp/scipy.bin"
    p_cpu=$(lower "$cpu" "$p_cpu") p_wall=$(lower "$wall" "$p_wall")
    read -r _ pf < "$tmp/scipy.out"
    p_filter=$(lower "$pf" "$p_filter")
done
rss "$tmp/rtq.bin" "$bin/rtq-filter" --band 3:25 --order 4 --zero-phase --binary "$tmp/in.bin"
rtq_rss=$rss_mb
rss "$tmp/scipy.out" "$PY" "$tmp/scipy_filter.py" "$tmp/in.bin" "$tmp/scipy.bin"
py_rss=$rss_mb

dev=$("$PY" - "$tmp/rtq.bin" "$tmp/scipy.bin" "$tmp/kernel.f64" <<'EOF'
import sys, numpy as np
def load(p):
    raw = open(p, "rb").read()
    return np.frombuffer(raw, dtype="<f8", offset=raw.index(b"#@end\n") + 6).reshape(-1, 2)
a, b = load(sys.argv[1]), load(sys.argv[2])
k = np.fromfile(sys.argv[3], dtype="<f8")
same = np.array_equal(a[:, 0], b[:, 0]) and np.array_equal(k, a[:, 1])
print("%.2e" % (np.max(np.abs(a[:, 1] - b[:, 1])) / np.max(np.abs(b[:, 1])) if same else -1))
EOF
)
if awk -v d="$dev" 'BEGIN { exit !(d < 0 || d > 1e-9) }'; then
    echo "bench_filter.sh: error: rtq-filter and sosfiltfilt differ (max rel. deviation $dev)" >&2
    exit 1
fi

k_ratio=$(ratio "$p_filter" "$k_rtq")
w_ratio=$(ratio "$p_cpu" "$r_cpu")
echo
printf '%-50s %8s %8s %10s\n' "step ($N samples)" "CPU s" "wall s" "maxRSS MB"
printf '%-50s %8s %8s %10s\n' "rtq_filter_zero_phase alone (librtq)" "$k_rtq" "-" "-"
printf '%-50s %8s %8s %10s\n' "sosfiltfilt alone" "$p_filter" "-" "-"
printf '%-50s %8s %8s %10s\n' "rtq-filter --band 3:25 --zero-phase --binary" "$r_cpu" "$r_wall" "$rtq_rss"
printf '%-50s %8s %8s %10s\n' "python: fromfile + sosfiltfilt + tofile" "$p_cpu" "$p_wall" "$py_rss"
echo
printf '%-50s %8s\n' "max deviation rtq vs scipy (rel. to peak):" "$dev"
printf '%-50s %8s  (target >= 3)\n' "filter alone, sosfiltfilt / rtq:" "$k_ratio"
printf '%-50s %8s  (target >= 8)\n' "whole process, python / rtq-filter:" "$w_ratio"
printf '%-50s %8s\n' "sosfiltfilt alone / whole rtq-filter process:" "$(ratio "$p_filter" "$r_cpu")"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
bench_record "zero-phase Butterworth" "sosfiltfilt" "$k_rtq" "$p_filter" "CPU s" "$k_ratio" 3
bench_record "filter pipeline" "scipy script" "$r_cpu" "$p_cpu" "CPU s" "$w_ratio" 8
