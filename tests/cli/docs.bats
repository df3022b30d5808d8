#!/usr/bin/env bats
# The documentation is true (issue 17): -h is --help in every tool.

load helper

# Every rtq program of the build.
all_tools() { for t in "$RTQ_BIN"/rtq "$RTQ_BIN"/rtq-*; do basename "$t"; done; }

@test "-h prints the same as --help and exits 0, in every tool" {
    local n=0
    for t in $(all_tools); do
        run "$t" -h
        [ "$status" -eq 0 ] || { echo "$t -h: exit $status" >&2; return 1; }
        diff <(printf '%s\n' "$output") <("$t" --help) || { echo "$t: -h differs from --help" >&2; return 1; }
        n=$((n + 1))
    done
    [ "$n" -ge 20 ]
    # -h among other short options, and after an operand, as getopt allows
    run rtq-cat -q -h
    [ "$status" -eq 0 ]
    [[ "${lines[0]}" == "rtq-cat - "* ]]
}

# What points outside the repository: the project's working notes
# (/work/shared/reference, DESIGN.md, STYLE.md), seed transcript files and
# their line numbers. Sources are cited by document, section and equation,
# and repository docs (docs/references.md §X) only.
OUTSIDE='seed [0-9]{3}[^;)]{0,30} l\. [0-9]|rtq reference|shared/reference|reference/[a-z-]+\.md|[0-9]{3}_[0-9a-f]{16}\.txt|\.txt,? l(ines|\.) [0-9]|STYLE\.md|DESIGN\.md|seeds/'

@test "--help and --list of every tool, the docs and the data files cite nothing outside the repository" {
    : > texts.txt
    for t in $(all_tools); do
        "$t" --help | sed "s|^|$t --help: |" >> texts.txt
        if "$t" --list > list.txt 2>/dev/null; then sed "s|^|$t --list: |" list.txt >> texts.txt; fi
    done
    [ "$(grep -c -- '--list: ' texts.txt)" -ge 20 ]
    (cd "$RTQ_SOURCE_DIR" && grep -rHn '' README.md docs data/*/*.json standards) >> texts.txt
    if grep -E "$OUTSIDE" texts.txt; then
        echo "outside references (above): cite the source and docs/references.md instead" >&2
        return 1
    fi
}

@test "stream headers cite nothing outside the repository" {
    rtq-psdmodel --psd kth-5-63-poor --channels level > a.rtq
    rtq-irr --psd silva-dias-low --length 200 > b.rtq
    rtq-modal seed-2dof > c.rtq
    rtq-contact --conicity --kmh 160 --amplitude 0.003 > d.rtq
    rtq-tq --show-limits --kmh 160 > e.rtq 2> e.err
    ! grep -hE "$OUTSIDE" a.rtq b.rtq c.rtq d.rtq e.rtq e.err
}

@test "every rtq-<tool> the README, docs/ and the --help texts name exists in the build; the README's table lists every tool" {
    { (cd "$RTQ_SOURCE_DIR" && cat README.md docs/*.md); for t in $(all_tools); do "$t" --help; done; } > texts.txt
    names=$(grep -ohE '(^|[^a-zA-Z0-9_./-])rtq-[a-z0-9]+\b' texts.txt | sed 's/^.*rtq-/rtq-/' | sort -u)
    [ "$(wc -w <<<"$names")" -ge 20 ]
    for n in $names; do
        [ "$n" = rtq-x ] && continue               # docs/cli.md's name for "any tool"
        [ -x "$RTQ_BIN/$n" ] || { echo "$n is named but not built" >&2; return 1; }
    done
    # `rtq VERB` in prose: a tool of the build or a verb of the dispatcher
    for v in $(grep -ohE '`rtq [a-z]+[^a-z:]' texts.txt | sed -E 's/`rtq ([a-z]+).*/\1/' | sort -u); do
        case $v in list|help|report) continue ;; esac   # the dispatcher's own verbs
        [ -x "$RTQ_BIN/rtq-$v" ] || { echo "'rtq $v' is named but rtq-$v is not built" >&2; return 1; }
    done
    for t in "$RTQ_BIN"/rtq-*; do
        grep -q "^| \`$(basename "$t")\` |" "$RTQ_SOURCE_DIR/README.md" ||
            { echo "$(basename "$t") is not in README.md's table of tools" >&2; return 1; }
    done
}

@test "--version names exactly the numeric libraries the tool runs with" {
    command -v ldd >/dev/null || skip "ldd not found"
    command -v nm >/dev/null || skip "nm not found"
    for t in "$RTQ_BIN"/rtq-*; do
        run "$t" --version
        [ "$status" -eq 0 ]
        [[ "${lines[0]}" == "$(basename "$t") (rtq) "* ]]
        shown=$(tr ',' '\n' <<<"${lines[1]}" | awk '{ print $1 }' | sort | tr '\n' ' ')
        # a library is in the tool when it is loaded (shared) or when the tool
        # holds code of it other than its version object (static archives:
        # CMakeLists.txt RTQ_STATIC_DEPS pulls those into every program)
        loaded=$({ ldd "$t" | awk '{ print $1 }' |
                     sed -nE 's/^lib(fftw3|gsl|lapacke|sundials_cvode|cjson)\.so.*/\1/p'
                   nm "$t" | awk '$2 == "T" { print $3 }' | grep -v '^LAPACKE_ilaver$' |
                     sed -nE 's/^(fftw|gsl|LAPACKE)_.*/\1/p' |
                     sed 's/^fftw$/fftw3/; s/^LAPACKE$/lapacke/'; } |
                 sed 's/fftw3/FFTW/; s/gsl/GSL/; s/lapacke/LAPACK/; s/sundials_cvode/SUNDIALS/; s/cjson/cJSON/' |
                 sort -u | tr '\n' ' ')
        [ "$shown" = "$loaded" ] || { echo "$t --version: '$shown', runs with '$loaded'" >&2; return 1; }
    done
    # the dispatcher is built on all five
    run rtq --version
    [[ "${lines[1]}" == "FFTW "*", GSL "*", LAPACK "*", SUNDIALS "*", cJSON "* ]]
}
