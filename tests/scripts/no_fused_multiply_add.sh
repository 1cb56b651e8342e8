#!/usr/bin/env bash
# With SWARMDRIVE_X86_64_V3 the core libraries are built with -ffp-contract=off, so that their
# results equal a build without AVX2/FMA bit for bit (runs are reproducible across machines).
# GCC 12 may still fuse a vectorised a·b ± c·d into vfmaddsub; this test fails, naming the
# functions, if any fused multiply-add instruction appears in the given archives or objects.
#   no_fused_multiply_add.sh LIB.a [LIB.a ...]
set -euo pipefail
found=0
for lib in "$@"; do
  [[ -f $lib ]] || { echo "no_fused_multiply_add: $lib: no such file" >&2; exit 2; }
  hits=$(objdump -d --no-show-raw-insn -C "$lib" | awk '
    /^[0-9a-f]+ <.*>:$/ { fn = $0 }
    /\tv?fn?m(add|sub)/ { print fn; n++ }
    END { exit n > 0 ? 0 : 1 }' | sort | uniq -c || true)
  if [[ -n $hits ]]; then
    echo "no_fused_multiply_add: $lib has fused multiply-adds in:" >&2
    echo "$hits" >&2
    found=1
  fi
done
((found == 0)) && echo "no_fused_multiply_add: none in $# libraries"
exit $found
