# lib.sh — set-up shared by the benchmarks (sourced by bench_*.sh).
#
#   bench_need_python NAME MODULE...   PY (default /usr/bin/python3) must import them
#   bench_need_time NAME               /usr/bin/time (peak memory) must exist
#   bench_tmpdir NAME                  sets tmp to a fresh directory, removed on exit
#   timed OUT CMD...                   runs CMD with stdout to OUT; sets secs, rss_mb
#   bench_best OUT CMD...              runs CMD REPS times (default 3) with stdout
#                                      to OUT; sets wall and cpu, each the best, in
#                                      seconds from the child's rusage (best_run.py:
#                                      to the microsecond; GNU time counts CPU in
#                                      10 ms steps, 10-30 % of a short process).
#                                      RM=GLOB removes those files before each run.
#   bench_record PATH PEER RTQ PEERV UNIT RATIO TARGET
#                                      one row of make bench's summary table:
#                                      the path measured, the peer, rtq's and the
#                                      peer's figure in UNIT, the ratio (> 1: rtq
#                                      better) and the target ratio; met = ratio
#                                      >= target. Appended to $RTQ_BENCH_SUMMARY
#                                      (set by run.sh; nothing when unset).
#
# Benchmarks are not tests: they print numbers and ratios, and fail only when
# something they need is missing or a tool fails.

PY=${PY:-/usr/bin/python3}
export LC_ALL=C
bench_lib_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

bench_need_python() {
    local name=$1
    shift
    local imports
    imports=$(printf '%s, ' "$@")
    if ! "$PY" -c "import ${imports%, }" 2>/dev/null; then
        echo "$name: error: $PY cannot import ${imports%, }" \
             "(apt-get install the python3-<module> packages, or set PY=)" >&2
        exit 2
    fi
}

bench_need_time() {
    if [ ! -x /usr/bin/time ]; then
        echo "$1: error: /usr/bin/time is missing (apt-get install time)" >&2
        exit 2
    fi
}

bench_tmpdir() {
    tmp=$(mktemp -d "/tmp/rtq-$1.XXXXXX")
    trap 'rm -rf "$tmp"' EXIT
}

timed() {
    local out=$1
    shift
    local t0 t1
    t0=$(date +%s.%N)
    /usr/bin/time -f %M -o "$tmp/rss" "$@" > "$out"
    t1=$(date +%s.%N)
    secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
    rss_mb=$(awk '{ v = $1 } END { printf "%.1f", v / 1024 }' "$tmp/rss")
}

bench_best() {
    local out=$1 res
    shift
    res=$(REPS=${REPS:-3} "$PY" "$bench_lib_dir/best_run.py" "$out" "$@") || exit 1
    read -r wall cpu <<< "$res"
}

bench_record() {
    [ -n "${RTQ_BENCH_SUMMARY:-}" ] || return 0
    local path=$1 peer=$2 rtq=$3 peerv=$4 unit=$5 ratio=$6 target=$7 met
    met=$(awk -v r="$ratio" -v t="$target" 'BEGIN { print (r + 0 >= t + 0) ? "yes" : "no" }')
    # text cells carry no blanks in a table stream (docs/stream.md)
    printf '%s %s %s %s %s %s %s %s\n' "${path// /_}" "${peer// /_}" "$rtq" \
        "$peerv" "${unit// /_}" "$ratio" "$target" "$met" >> "$RTQ_BENCH_SUMMARY"
}
