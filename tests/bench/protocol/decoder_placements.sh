#!/usr/bin/env bash
# The decoder's resynchronisation benchmark at 20 stack placements: each run moves the stack by padding the
# environment (ASLR off), and prints each adversarial input's CPU time as a multiple of random bytes'.
#   tests/bench/protocol/decoder_placements.sh [build/bin/bench_protocol]
set -euo pipefail
bin=${1:-build/bin/bench_protocol}
[[ -x "$bin" ]] || { echo "decoder_placements: no benchmark at $bin (build first)" >&2; exit 2; }
printf '%6s %11s %9s %7s %13s\n' pad random_ms FAFBCC FAFB max_headers
for pad in 0 64 128 200 272 336 400 464 528 592 656 720 784 848 912 976 1040 1200 1400 1600; do
  padding=$(head -c "$pad" /dev/zero | tr '\0' x)
  setarch -R env -i PAD="$padding" "$bin" --benchmark_filter=decoder_resync --benchmark_min_time=0.2 \
      --benchmark_format=csv 2>/dev/null |
    awk -F, -v pad="$pad" '/decoder_resync/ { gsub(/"/, "", $1); t[$1] = $4 }
      END { r = t["decoder_resync/random_bytes"]
            printf "%6d %11.2f %8.2fx %6.2fx %12.2fx\n", pad, r / 1e6, t["decoder_resync/repeated_FAFBCC"] / r,
                   t["decoder_resync/repeated_FAFB"] / r, t["decoder_resync/max_headers_full_of_FA"] / r }'
done
