#!/usr/bin/env bash
# Run 70: where the fused batch kernel's spills sit, by source line. The
# object .prebuilt/lineinfo/cuda_simulator.cu.o is libtryon_cuda's simulator
# built on the development machine (no GPU) with -lineinfo for sm_90, at
# 04b1ff8 (cmake -DCMAKE_CUDA_FLAGS="-lineinfo -Xptxas -v", target
# tryon_cuda); that machine has no nvdisasm or cuobjdump, the device does.
# No GPU work: about 20 s after the start. Carry .prebuilt/lineinfo.
set -u
O=$PWD/.prebuilt/lineinfo/cuda_simulator.cu.o
T=$(dirname $(command -v nvcc 2>/dev/null || echo /usr/local/cuda/bin/nvcc))
mkdir -p /tmp/cubins && cd /tmp/cubins
$T/cuobjdump -xelf all $O > $OUT/extract.log 2>&1; ls -la >> $OUT/extract.log
for c in *.cubin; do
  $T/nvdisasm -gi -c $c > $OUT/$c.sass 2> $OUT/$c.err || $T/nvdisasm -g -c $c > $OUT/$c.sass 2>> $OUT/$c.err
  $T/cuobjdump -res-usage $c > $OUT/$c.res 2>&1
done
cd - > /dev/null
# Keep a cubin's SASS only where it could not be read here.
for s in $OUT/*.sass; do
  grep -q fused_kernel $s || { rm $s; continue; }
  # Run 71 found every local access under the kernel's own line: keep a
  # sample of the line comments, to see how nvdisasm names inlined lines.
  grep -m 300 -B1 -A1 '//##' $s > ${s%.sass}.line-sample
  python3 docs/gpu-2026-12-24e/spill_lines.py $s 30 > ${s%.sass}.spills && rm $s || gzip -9 $s
  grep -A12 "Verlet, tryon::LbvhView, tryon::LbvhRefit>, 1, (tryon::SolverStages)1" ${s%.sass}.spills || true
done
