#!/bin/sh
# Instruction counts (callgrind, load-independent) of one image per case, and the ratios
# kernel / hand and kernel / hand-flat:
#   benchmarks/count_instructions.sh [BENCH_BINARY] [SIZE]
# BENCH_BINARY defaults to build/release/benchmarks/brume-bench-march, SIZE to 64.
set -eu
bench=${1:-build/release/benchmarks/brume-bench-march}
size=${2:-64}
command -v valgrind >/dev/null || { echo "count_instructions.sh: valgrind not found (Debian valgrind)" >&2; exit 2; }
[ -x "$bench" ] || { echo "count_instructions.sh: '$bench' is not an executable benchmark" >&2; exit 2; }
count() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect='*render_once*' \
        "$bench" --size="$size" --once="$1" 2>&1 | sed -n 's/.*Collected : *\([0-9]*\).*/\1/p'
}
printf '%-14s %14s %14s %14s %8s %8s\n' case kernel hand hand-flat ratio "ratio flat"
for type in float double; do
    for field in cloud sphere; do
        k=$(count kernel/$type/$field)
        h=$(count hand/$type/$field)
        f=$(count hand-flat/$type/$field)
        awk -v c="$type/$field" -v k="$k" -v h="$h" -v f="$f" \
            'BEGIN { printf "%-14s %14d %14d %14d %8.3f %8.3f\n", c, k, h, f, k / h, k / f }'
    done
done
