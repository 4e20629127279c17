#!/bin/bash
# bench_mpi: the throughput of wmaze-mpi on N ranks against one process with one thread, on the same run, and
# the results compared byte for byte (docs/performance.md §3). A measurement, not a ctest test. The ranks are
# not bound to cores (--bind-to none): on a machine shared with other work a bound rank can be left on a busy core.
#   tests/bench/app/bench_mpi.sh [BUILD_DIR] [RANKS] [-- REPRODUCE ARGS]   (default: build 2 -- sweep-som20 --trials 25)
# MPIRUN_ARGS adds options to mpirun, e.g. one node's shared memory only (Open MPI then loads fewer components):
#   MPIRUN_ARGS="--mca pml ob1 --mca btl self,vader --mca mtl ^ofi,psm,psm2" tests/bench/app/bench_mpi.sh
set -euo pipefail
build=$(realpath "${1:-build}")
ranks=${2:-2}
shift $(($# >= 2 ? 2 : $#))
[[ ${1:-} == -- ]] && shift
run=("$@")
((${#run[@]} > 0)) || run=(sweep-som20 --trials 25)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d /tmp/wmaze-bench-mpi-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
# Once first, so that both timed runs load the SOM from the cache.
"$build/bin/wmaze" reproduce "${run[@]}" --trials 1 --threads 1 --quiet --out "$tmp/warm" >/dev/null 2>&1 || true
seconds() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N); awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }'; }
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
one=$(seconds "$build/bin/wmaze" reproduce "${run[@]}" --threads 1 --quiet --out "$tmp/one")
# The ceiling the machine gives right now: the same process with N threads.
threads=$(seconds "$build/bin/wmaze" reproduce "${run[@]}" --threads "$ranks" --quiet --out "$tmp/threads")
read -r -a extra <<< "${MPIRUN_ARGS:-}"
many=$(seconds mpirun --oversubscribe --bind-to none "${extra[@]}" -np "$ranks" "$build/bin/wmaze-mpi" reproduce "${run[@]}" --threads 1 --quiet --out "$tmp/mpi")
echo "load average after:  $(cut -d' ' -f1-3 /proc/loadavg)"
cells=$(find "$tmp/one" -name episodes.csv | wc -l)
printf 'reproduce %s\n' "${run[*]}"
printf '  one process, one thread:       %7.1f s\n' "$one"
printf '  mpirun --bind-to none %s-np %d, one thread each: %7.1f s\n' "${MPIRUN_ARGS:+$MPIRUN_ARGS }" "$ranks" "$many"
printf '  one process, %d threads:        %7.1f s\n' "$ranks" "$threads"
printf '  throughput ratio: %.2fx with %d ranks (%d threads in one process: %.2fx)\n' \
  "$(awk -v a="$one" -v b="$many" 'BEGIN { print a / b }')" "$ranks" "$ranks" "$(awk -v a="$one" -v b="$threads" 'BEGIN { print a / b }')"
same=yes
while IFS= read -r f; do
  rel=${f#"$tmp/one/"}
  cmp -s "$f" "$tmp/mpi/$rel" || { same=no; echo "  differs: $rel"; }
done < <(find "$tmp/one" \( -name summary.json -o -name episodes.csv -o -name tables.json \) -not -path '*/journal/*')
echo "  summary.json, episodes.csv and tables.json of all $cells cells identical: $same"
