#!/usr/bin/env bash
# bench_cat.sh BIN_DIR — stream throughput of rtq-cat against pandas.
#
# Generates N rows (default 1e7) x 5 columns (x plus 4 normal random columns,
# sd 1e-3, full precision) as a binary stream with numpy (gen_stream.py),
# then times, best of REPEAT (default 5) runs each:
#   rtq-cat binary -> text       MB/s of text written (target >= 300)
#   rtq-cat text -> binary       MB/s of text read
#   rtq-cat binary -> binary     MB/s of binary read (target >= 1000)
#   pandas.read_csv -> .npy      MB/s of text read (pandas_read.py; rtq >= 5x)
#   dd text file -> file         the machine's limit: copying the text bytes
#   dd text file -> /dev/null    reading them (page cache, memory bandwidth)
# and the peak memory of rtq-cat over M rows (default 10*N, i.e. 1e8) piped
# from gen_stream.py (target < 50 MB). Rates are given per wall second and
# per CPU second (user + sys of the process): on a shared machine the CPU
# figure is the stable one, and the recorded rows use it. The steps that
# are compared run alternately (rtq's text read and pandas, one run each per
# round), so that both see the same neighbours; REPEAT defaults to 5.
# BASE=DIR (another build's bin directory, e.g. of main) adds its rtq-cat
# to the text rounds: before and after in the same run.
# Quick run: N=100000 bench_cat.sh BIN.
set -euo pipefail

if [ $# -ne 1 ] || [ ! -x "$1/rtq-cat" ]; then
    echo "usage: bench_cat.sh BIN_DIR   (directory holding rtq-cat)" >&2
    exit 2
fi
bin=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
N=${N:-10000000}
M=${M:-$((10 * N))}
REPEAT=${REPEAT:-5}
BASE=${BASE:-}
if [ -n "$BASE" ] && [ ! -x "$BASE/rtq-cat" ]; then
    echo "bench_cat.sh: error: BASE=$BASE holds no rtq-cat" >&2
    exit 2
fi
# Debian's python has python3-numpy and python3-pandas; a pyenv python3 on
# PATH usually has neither.
. "$here/lib.sh"
bench_need_python bench_cat.sh numpy pandas
bench_need_time bench_cat.sh

bench_tmpdir bench-cat


size_mb() { awk -v b="$(stat -c %s "$1")" 'BEGIN { printf "%.1f", b / 1e6 }'; }
rate() { awk -v mb="$1" -v s="$2" 'BEGIN { printf "%.0f", (s > 0 ? mb / s : 0) }'; }

rows=()
row() {   # name MB wall-seconds wall-MB/s cpu-seconds cpu-MB/s rss
    rows+=("$(printf '%-28s %8s %8s %8s %8s %8s %9s' "$@")")
}

# once OUT CMD...: CMD with stdout to OUT once; sets w and c (wall and CPU
# = user + sys seconds) and rss_mb (peak resident).
once() {
    local out=$1 t0 t1
    shift
    t0=$(date +%s.%N)
    /usr/bin/time -f '%M %U %S' -o "$tmp/usage" "$@" > "$out"
    t1=$(date +%s.%N)
    w=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
    c=$(awk '{ printf "%.3f", $2 + $3 }' "$tmp/usage")
    rss_mb=$(awk '{ printf "%.1f", $1 / 1024 }' "$tmp/usage")
}

# keep NAME: the smaller of $w, $c and the recorded NAME_wall, NAME_cpu.
keep() {
    local vw="${1}_wall" vc="${1}_cpu"
    printf -v "$vw" '%s' "$(awk -v a="$w" -v b="${!vw:-$w}" 'BEGIN { print (a < b ? a : b) }')"
    printf -v "$vc" '%s' "$(awk -v a="$c" -v b="${!vc:-$c}" 'BEGIN { print (a < b ? a : b) }')"
}

# best OUT CMD...: CMD with stdout to OUT, REPEAT times; sets wall and cpu
# (user + sys) seconds, each the smallest of the runs, and rss_mb (peak).
best() {
    local out=$1 r
    shift
    best_wall=; best_cpu=
    for ((r = 0; r < REPEAT; r++)); do
        once "$out" "$@"
        keep best
    done
    wall=$best_wall; cpu=$best_cpu
}

echo "generating $N rows x 5 columns (numpy) in $tmp"
"$PY" "$here/gen_stream.py" "$N" -o "$tmp/in.bin"
bin_mb=$(size_mb "$tmp/in.bin")

# Text writing: rtq-cat (and BASE's, alternately) binary -> text.
write_wall=; write_cpu=; bwrite_wall=; bwrite_cpu=
for ((r = 0; r < REPEAT; r++)); do
    once "$tmp/in.txt" "$bin/rtq-cat" "$tmp/in.bin"
    keep write
    write_rss=$rss_mb
    if [ -n "$BASE" ]; then
        once "$tmp/base.txt" "$BASE/rtq-cat" "$tmp/in.bin"
        keep bwrite
    fi
done
txt_mb=$(size_mb "$tmp/in.txt")
write_rate=$(rate "$txt_mb" "$write_cpu")
row "rtq-cat binary->text" "$txt_mb" "$write_wall" "$(rate "$txt_mb" "$write_wall")" "$write_cpu" \
    "$write_rate" "$write_rss"
if [ -n "$BASE" ]; then
    row "BASE binary->text" "$txt_mb" "$bwrite_wall" "$(rate "$txt_mb" "$bwrite_wall")" \
        "$bwrite_cpu" "$(rate "$txt_mb" "$bwrite_cpu")" "-"
    # the same bytes, history line aside
    if ! cmp -s <(grep -v '^#@history' "$tmp/in.txt") <(grep -v '^#@history' "$tmp/base.txt"); then
        echo "bench_cat.sh: note: BASE writes other text than $bin/rtq-cat" >&2
    fi
    rm -f "$tmp/base.txt"
fi

# Text reading: rtq-cat text -> binary and pandas alternately (and BASE's).
read_wall=; read_cpu=; pd_wall=; pd_cpu=; bread_wall=; bread_cpu=
for ((r = 0; r < REPEAT; r++)); do
    once "$tmp/back.bin" "$bin/rtq-cat" --binary "$tmp/in.txt"
    keep read
    read_rss=$rss_mb
    once "$tmp/pandas.out" "$PY" "$here/pandas_read.py" "$tmp/in.txt" "$tmp/in.npy"
    keep pd
    pandas_rss=$rss_mb
    if [ -n "$BASE" ]; then
        once /dev/null "$BASE/rtq-cat" --binary "$tmp/in.txt"
        keep bread
    fi
done
rtq_text_rate=$(rate "$txt_mb" "$read_cpu")
rtq_text_wall=$(rate "$txt_mb" "$read_wall")
row "rtq-cat text->binary" "$txt_mb" "$read_wall" "$rtq_text_wall" "$read_cpu" "$rtq_text_rate" \
    "$read_rss"
if [ -n "$BASE" ]; then
    row "BASE text->binary" "$txt_mb" "$bread_wall" "$(rate "$txt_mb" "$bread_wall")" \
        "$bread_cpu" "$(rate "$txt_mb" "$bread_cpu")" "-"
fi
# The body must survive text exactly: compare the last N*40 bytes.
body=$((N * 40))
if ! cmp -s <(tail -c "$body" "$tmp/in.bin") <(tail -c "$body" "$tmp/back.bin"); then
    echo "bench_cat.sh: error: binary -> text -> binary changed the values" >&2
    exit 1
fi
pandas_rate=$(rate "$txt_mb" "$pd_cpu")
pandas_wall=$(rate "$txt_mb" "$pd_wall")
row "pandas read_csv -> npy" "$txt_mb" "$pd_wall" "$pandas_wall" "$pd_cpu" "$pandas_rate" "$pandas_rss"
read -r prow pcol < "$tmp/pandas.out"
if [ "$prow" != "$N" ] || [ "$pcol" != 5 ]; then
    echo "bench_cat.sh: error: pandas read $prow x $pcol values" >&2
    exit 1
fi
rm -f "$tmp/in.npy" "$tmp/back.bin"

best /dev/null "$bin/rtq-cat" --binary "$tmp/in.bin"
bb_rate=$(rate "$bin_mb" "$wall")
row "rtq-cat binary->binary" "$bin_mb" "$wall" "$bb_rate" "$cpu" "$(rate "$bin_mb" "$cpu")" "$rss_mb"

# The machine's limits for the same bytes: copying the text file (what
# binary -> text must at least do: write that many bytes) and reading it.
best /dev/null dd if="$tmp/in.txt" of="$tmp/copy.txt" bs=1M status=none
copy_rate=$(rate "$txt_mb" "$cpu")
row "dd text -> file (limit)" "$txt_mb" "$wall" "$(rate "$txt_mb" "$wall")" "$cpu" "$copy_rate" "$rss_mb"
rm -f "$tmp/copy.txt"
best /dev/null dd if="$tmp/in.txt" of=/dev/null bs=1M status=none
read_limit=$(rate "$txt_mb" "$cpu")
row "dd text -> null (limit)" "$txt_mb" "$wall" "$(rate "$txt_mb" "$wall")" "$cpu" "$read_limit" "$rss_mb"
rm -f "$tmp/in.txt"

# Memory over M rows: the input never exists as a file.
t0=$(date +%s.%N)
"$PY" "$here/gen_stream.py" "$M" |
    /usr/bin/time -f %M -o "$tmp/rss" "$bin/rtq-cat" --binary > /dev/null
t1=$(date +%s.%N)
secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
big_mb=$(awk -v m="$M" 'BEGIN { printf "%.1f", m * 40 / 1e6 }')
big_rss=$(awk '{ v = $1 } END { printf "%.1f", v / 1024 }' "$tmp/rss")
row "rtq-cat $M rows, pipe" "$big_mb" "$secs" "$(rate "$big_mb" "$secs")" "-" "-" "$big_rss"

echo
printf '%-28s %8s %8s %8s %8s %8s %9s\n' "step ($N rows x 5)" "MB" "wall s" "MB/s" "CPU s" \
    "MB/CPUs" "maxRSS MB"
printf '%s\n' "${rows[@]}"
echo "(best of $REPEAT runs; CPU s = user + sys of the process)"
echo
ratio=$(awk -v a="$rtq_text_rate" -v b="$pandas_rate" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')
wratio=$(awk -v a="$rtq_text_wall" -v b="$pandas_wall" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')
write_ratio=$(awk -v a="$write_rate" 'BEGIN { printf "%.2f", a / 300 }')
printf '%-44s %8s  (target >= 300)\n' "text writing MB per CPU second:" "$write_rate"
printf '%-44s %8s  (per wall second %s)\n' "text reading, rtq-cat / pandas (CPU):" "$ratio" "$wratio"
printf '%-44s %8s  (target >= 1000)\n' "binary->binary MB/s:" "$bb_rate"
printf '%-44s %8s  (target < 50)\n' "max RSS over $M rows, MB:" "$big_rss"
printf '%-44s %8s  (copy of the text file: %s MB/CPU s)\n' "text writing, fraction of the dd limit:" \
    "$(awk -v a="$write_rate" -v b="$copy_rate" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')" "$copy_rate"
printf '%-44s %8s  (reading the text file: %s MB/CPU s)\n' "text reading, fraction of the dd limit:" \
    "$(awk -v a="$rtq_text_rate" -v b="$read_limit" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')" "$read_limit"

# make bench summary (issue 18): text write against its 300 MB/s target,
# text read against pandas (target 5x); both per CPU second.
bench_record "text write" "target 300 MB/s" "$write_rate" 300 "MB/CPUs" "$write_ratio" 1
bench_record "text read" "pandas read_csv" "$rtq_text_rate" "$pandas_rate" "MB/CPUs" "$ratio" 5
