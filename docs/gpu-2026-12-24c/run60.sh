#!/usr/bin/env bash
# Run 60, one call (about 450 s): the batch kernel with blocks of 1,024
# threads at one block a multiprocessor (batch-1024-threads.patch, "t1024")
# against main. At one block main's block is 512 threads with up to 128
# registers; the patch's is 1,024 threads with 64 (ptxas: the spills of the
# two-block kernel, 540 / 744 bytes with Gauss-Seidel), as many threads a
# multiprocessor as main's two blocks, and one garment's shared memory
# (86 KB for a 7K skirt) where two take 172 KB, leaving L1 the rest. The
# patch's blocks_per_sm:2 rows run main's code: a control in the same
# process.
#  1. BM_CesiumBatch at 1,056 pairs, 1 and 2 blocks a multiprocessor, both
#     solvers, and BM_RumbaBatch, 132 pairs, Gauss-Seidel: main, t1024;
#  2. t1024's whole test_cuda, memcheck and racecheck on its one-block
#     batch cases;
#  3. step 1 again, t1024 first;
#  4. main's single-garment target rows and the LBVH build of 1M triangles.
# Carry .prebuilt/main, .prebuilt/t1024 and .deps (make_prebuilt60.sh).
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for n in main t1024; do [ -e /tmp/$n ] || ln -s $M /tmp/$n; done
MAIN=$R/.prebuilt/main NEW=$R/.prebuilt/t1024
LOGS=/tmp/run60-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
BATCH='BM_CesiumBatch/pairs:1056/|BM_RumbaBatch/pairs:132/jacobi:0'
bench batch-main1 $MAIN "$BATCH" 100
bench batch-t10241 $NEW "$BATCH" 100
batch_checks $NEW t1024 'Gauss-Seidel\, 1' 'Jacobi\, 1'
LD_LIBRARY_PATH=$NEW:$D job racecheck-Gauss-Seidel 200 env TRYON_CUDA_GRAPHS=0 \
  compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel $NEW/test_cuda \
  'cuda: a batch equals single runs\, Gauss-Seidel\, 1 block*' &
wait
save
bench batch-t10242 $NEW "$BATCH" 100
bench batch-main2 $MAIN "$BATCH" 100
bench targets-main $MAIN 'BM_RumbaFrame/garment:[0-3]/fused:[01]/jacobi:[01]/threads:0/|BM_CudaLbvhBuild/1000000' 240
echo "(all done at $(( $(date +%s) - start )) s)"
