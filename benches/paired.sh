#!/usr/bin/env bash
# A paired comparison of two commits on the same sweep (docs/PERFORMANCE.md, "The
# paired guard").
#
# Builds each commit in a worktree of its own (removed afterwards) into a target
# directory of its own, then runs the same sweep with both binaries in turn, A B A B ...,
# so that a machine whose speed drifts slows both alike. It checks that the two
# trials.csv files agree on every measure column (a faster binary must compute the same
# trials), and prints each run's times, the medians and the ratio of the medians.
#
# Usage: benches/paired.sh [-n PAIRS] [BASE [HEAD]] [-- SWEEP-ARGS...]
#   PAIRS      how many A B pairs to time (default 5)
#   BASE       the commit compared against (default d7356a3, the first wave's release)
#   HEAD       the commit to time (default HEAD)
#   SWEEP-ARGS the cooplearn command to time, without --out (default:
#              sweep-k --trials 10 --threads 1 --quiet --force)
#
# Binaries are kept in $PAIRED_CACHE/<commit> (default /tmp/cooplearn-paired), so a
# second run of the same commits does not build again. Needs bash, git, cargo and GNU
# time (/usr/bin/time).
set -euo pipefail

pairs=5
while getopts "n:h" opt; do
    case $opt in
        n) pairs=$OPTARG ;;
        h) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
        *) exit 2 ;;
    esac
done
shift $((OPTIND - 1))
base=d7356a3
head=HEAD
if [[ $# -gt 0 && $1 != -- ]]; then base=$1; shift; fi
if [[ $# -gt 0 && $1 != -- ]]; then head=$1; shift; fi
if [[ $# -gt 0 && $1 == -- ]]; then shift; fi
if [[ $# -gt 0 ]]; then
    sweep=("$@")
else
    sweep=(sweep-k --trials 10 --threads 1 --quiet --force)
fi

repo=$(git rev-parse --show-toplevel)
cache=${PAIRED_CACHE:-/tmp/cooplearn-paired}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$cache"

# The release binary of commit $1, built once into $cache/<full hash>/.
binary() {
    local commit dir tree
    commit=$(git -C "$repo" rev-parse --verify "$1^{commit}")
    dir=$cache/$commit
    if [[ ! -x $dir/cooplearn ]]; then
        tree=$scratch/tree-$commit
        git -C "$repo" worktree add --quiet --detach "$tree" "$commit" >&2
        echo "building $1 ($commit)" >&2
        cargo build --quiet --locked --release --manifest-path "$tree/Cargo.toml" \
            --target-dir "$dir/target" >&2
        cp "$dir/target/release/cooplearn" "$dir/cooplearn"
        git -C "$repo" worktree remove --force "$tree" >&2
    fi
    echo "$dir/cooplearn"
}

# The measure columns of a trials.csv (from `trial` on), sorted by row, so two
# binaries whose tables differ only in the parameter columns compare equal.
measures() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "trial") from = i }
             { line = $from; for (i = from + 1; i <= NF; i++) line = line "," $i; print line }' \
        "$1" | { IFS= read -r header; echo "$header"; sort; }
}

# Runs binary $1 as run $2 of side $3, appending "cpu wall peak" to $scratch/$3.
timed() {
    local out=$scratch/out-$3
    rm -rf "$out"
    /usr/bin/time -f "%U %S %e %M" -o "$scratch/time" \
        "$1" "${sweep[@]}" --out "$out" > /dev/null
    read -r user sys wall peak < "$scratch/time"
    local cpu
    cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
    echo "$cpu $wall $peak" >> "$scratch/$3"
    printf '  %s run %d: cpu %6.2f s  wall %6.2f s  peak %6d KB\n' "$3" "$2" "$cpu" "$wall" "$peak"
}

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

a=$(binary "$head")
b=$(binary "$base")
echo "A = $head, B = $base; cooplearn ${sweep[*]}; $pairs pairs"
timed "$a" 0 A > /dev/null  # a warm-up of each, not counted
timed "$b" 0 B > /dev/null
: > "$scratch/A"
: > "$scratch/B"
for i in $(seq 1 "$pairs"); do
    timed "$a" "$i" A
    timed "$b" "$i" B
done

if ! diff <(measures "$scratch/out-A/trials.csv") <(measures "$scratch/out-B/trials.csv") > /dev/null; then
    echo "the two trials.csv differ in their measure columns" >&2
    exit 1
fi
echo "trials.csv: every measure column agrees ($(($(wc -l < "$scratch/out-A/trials.csv") - 1)) trials)"

# The ratio pair by pair (run i of A over run i of B), whose median holds even when the
# machine's speed drifts between pairs.
pair_ratio=$(paste -d' ' <(cut -d' ' -f1 "$scratch/A") <(cut -d' ' -f1 "$scratch/B") |
    awk '{ printf "%.4f\n", $1 / $2 }' | median)
for col in 1 2 3; do
    name=$(echo "cpu wall peak" | cut -d' ' -f$col)
    ma=$(cut -d' ' -f$col "$scratch/A" | median)
    mb=$(cut -d' ' -f$col "$scratch/B" | median)
    awk -v n="$name" -v a="$ma" -v b="$mb" \
        'BEGIN { printf "median %-4s  A %10s  B %10s  A/B %.3f\n", n, a, b, a / b }'
done
printf "median of the %d pairs' cpu ratios, A/B %.3f\n" "$pairs" "$pair_ratio"
