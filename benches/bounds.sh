#!/usr/bin/env bash
# The machine's bounds that BENCHMARKS.md ("The same bench on 2026-12-21 (later), and what
# bounds each miss") sets the whole-command misses against, measured with no blastlab code:
#   bash benches/bounds.sh [BENCH_DIR]
# - fresh memory: a C program maps 100 MB, writes it, then writes it again, in 4 KiB pages
#   and advised for huge pages (three runs each);
# - the floor: an empty C program, and the same linked against Debian's libhdf5_serial
#   (median of 30 starts each);
# - zstd: python zstandard decompressing every chunk of BENCH_DIR/python.mcap on one core
#   (the bench's file: BLASTLAB_BENCH_DIR=BENCH_DIR cargo bench --bench as_user_runs writes
#   it), when BENCH_DIR is given.
# Needs gcc; the zstd part needs .venv-xtest (scripts/setup.sh --python).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
t="$(mktemp -d)"
trap 'rm -rf "$t"' EXIT

cat > "$t/fresh.c" <<'EOF'
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
static double now(void) { struct timespec s; clock_gettime(CLOCK_MONOTONIC, &s); return s.tv_sec + s.tv_nsec * 1e-9; }
int main(int argc, char **argv) {
  size_t n = (size_t)100 << 20, huge = (size_t)2 << 20;
  double a = now();
  char *p = mmap(0, n + huge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return 1;
  char *q = (char *)(((size_t)p + huge - 1) & ~(huge - 1));
  madvise(q, n, argc > 1 ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
  memset(q, 1, n);
  double b = now();
  memset(q, 2, n);
  double c = now();
  printf("%s pages: first write %.1f ms (%.2f GB/s), second %.1f ms\n", argc > 1 ? "huge" : "4 KiB",
         (b - a) * 1e3, n / (b - a) / 1e9, (c - b) * 1e3);
  return 0;
}
EOF
gcc -O2 "$t/fresh.c" -o "$t/fresh"
for _ in 1 2 3; do "$t/fresh"; "$t/fresh" huge; done

echo 'int main(void) { return 0; }' > "$t/empty.c"
gcc -O2 "$t/empty.c" -o "$t/empty"
gcc -O2 "$t/empty.c" -o "$t/empty_hdf5" -Wl,--no-as-needed \
  -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5
echo "libraries loaded with libhdf5_serial: $(ldd "$t/empty_hdf5" | wc -l)"
python3 - "$t/empty" "$t/empty_hdf5" <<'EOF'
import statistics, subprocess, sys, time
for exe in sys.argv[1:]:
    ts = []
    for _ in range(30):
        a = time.perf_counter()
        subprocess.run([exe])
        ts.append(time.perf_counter() - a)
    print(f"{exe.rsplit('/', 1)[-1]}: {statistics.median(ts) * 1e3:.2f} ms median of 30 starts")
EOF

if [ -n "${1:-}" ]; then
  "$root/.venv-xtest/bin/python" - "$1/python.mcap" <<'EOF'
import statistics, sys, time
import zstandard
from mcap.records import Chunk
from mcap.stream_reader import StreamReader
with open(sys.argv[1], "rb") as f:
    chunks = [r for r in StreamReader(f, emit_chunks=True).records if isinstance(r, Chunk)]
d = zstandard.ZstdDecompressor()
ts = []
for _ in range(7):
    a = time.perf_counter()
    for c in chunks:
        d.decompress(c.data, max_output_size=c.uncompressed_size)
    ts.append(time.perf_counter() - a)
mb = sum(c.uncompressed_size for c in chunks) / 1e6
print(f"zstd, one core: {len(chunks)} chunks, {mb:.1f} MB in {statistics.median(ts) * 1e3:.1f} ms (median of 7, min {min(ts) * 1e3:.1f})")
EOF
fi
