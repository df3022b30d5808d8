#!/bin/bash
# install-deps.sh — install the Debian packages rtq needs to build and test.
#
#   scripts/install-deps.sh           build and test dependencies
#   scripts/install-deps.sh --bench   also pandas, for tests/bench
#   scripts/install-deps.sh --browser also try chromium (large), for the report's
#                                     headless-browser test; if it cannot be
#                                     installed, a warning, and that test skips
#   scripts/install-deps.sh --campaign also try the engines of rtq-campaign:
#                                     GNU parallel, Slurm and munge (the Slurm
#                                     test runs a one-node cluster on localhost);
#                                     if they cannot be installed, a warning,
#                                     and those tests skip
#   scripts/install-deps.sh --readers also try pandas and GNU Octave, for the
#                                     tests of python/rtq_stream.py and
#                                     octave/rtq_read.m; without them, a
#                                     warning, and those tests skip
#   scripts/install-deps.sh --fuzz    also try clang (libFuzzer), for make fuzz
#   scripts/install-deps.sh --list    print the package names and exit
#
# Idempotent: asks dpkg-query first and runs apt-get (update + install) only
# for what is missing.  Runs apt-get directly as root, through sudo otherwise.
set -euo pipefail

core=(gcc make libc6-dev cmake pkg-config
      libfftw3-dev libgsl-dev liblapacke-dev libsundials-dev libcjson-dev
      liblapack-dev libblas-dev gfortran      # reference LAPACK/BLAS archives + libgfortran.a:
                                              # the programs link them statically (CMakeLists.txt)
      bats gnuplot-nox jq                             # jq: the report test reads limit files
      help2man                                        # man pages from each tool's --help
      python3 python3-numpy python3-scipy)   # scipy: reference values in CLI tests
bench=(python3-pandas time)   # time: /usr/bin/time for peak memory
browser=(chromium)            # --browser: headless screenshot test of the report
campaign=(parallel slurm-wlm munge)   # --campaign: rtq-campaign's engines
readers=(python3-pandas octave)       # --readers: the Python and Octave readers' tests
fuzz=(clang)                  # --fuzz: the libFuzzer harnesses of tests/fuzz

want=("${core[@]}")
optional=()      # tried, but a failure to install them is only a warning
list_only=0
for arg in "$@"; do
    case $arg in
        --bench) want+=("${bench[@]}") ;;
        --browser) optional+=("${browser[@]}") ;;
        --campaign) optional+=("${campaign[@]}") ;;
        --readers) optional+=("${readers[@]}") ;;
        --fuzz) optional+=("${fuzz[@]}") ;;
        --list)  list_only=1 ;;
        -h|--help) sed -n '2,20s/^# \{0,1\}//p' "$0"; exit 0 ;;
        *) echo "rtq: install-deps.sh: unknown option '$arg' (try --help)" >&2; exit 2 ;;
    esac
done
if [ "$list_only" = 1 ]; then
    printf '%s\n' "${want[@]}" "${optional[@]}"
    exit 0
fi

installed() {
    [ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null)" = installed ]
}

# missing_of PKG... : the packages not installed (all of them without dpkg).
missing_of() {
    local pkg
    for pkg in "$@"; do
        if ! command -v dpkg-query >/dev/null 2>&1 || ! installed "$pkg"; then
            printf '%s\n' "$pkg"
        fi
    done
}
mapfile -t missing < <(missing_of "${want[@]}")
mapfile -t missing_optional < <(missing_of "${optional[@]}")

if [ "${#missing[@]}" -eq 0 ] && [ "${#missing_optional[@]}" -eq 0 ]; then
    echo "rtq: all $(( ${#want[@]} + ${#optional[@]} )) packages present"
    exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
    echo "rtq: error: apt-get not found; install these Debian packages (or your" \
         "system's equivalents) by hand: ${missing[*]}" >&2
    exit 1
fi

as_root=()
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
        as_root=(sudo)
    else
        echo "rtq: error: not root and sudo not found; as root run:" \
             "apt-get install ${missing[*]}" >&2
        exit 1
    fi
fi

export DEBIAN_FRONTEND=noninteractive
apt() { "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get "$@" </dev/null; }
echo "rtq: installing: ${missing[*]} ${missing_optional[*]}"
apt update -q
if [ "${#missing[@]}" -gt 0 ]; then
    apt install -y -q --no-install-recommends "${missing[@]}"
fi
if [ "${#missing_optional[@]}" -gt 0 ] &&
   ! apt install -y -q --no-install-recommends "${missing_optional[@]}"; then
    echo "rtq: warning: could not install ${missing_optional[*]}; the tests" \
         "that need them will be skipped" >&2
fi
