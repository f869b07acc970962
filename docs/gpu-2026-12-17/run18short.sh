# Run 18 (short): the cluster-path cases under racecheck, the cluster-size test plainly.
L=$PWD/.prebuilt; mkdir -p /tmp/d; for f in .deps/*.deb; do dpkg -x "$f" /tmp/d; done
export LD_LIBRARY_PATH=$L:/tmp/d/usr/lib/x86_64-linux-gnu
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
R="compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel --kernel-name kns=cub"
one() { # LOG ENV CASE
  env TRYON_CUDA_GRAPHS=0 $2 timeout 125 $R $L/test_cuda "$3" > /tmp/$1.log 2>&1
  echo "$1 rc $? [$2] $3: $(grep -E 'RACECHECK SUMMARY|Internal Sanitizer|test cases|All tests' /tmp/$1.log | tr '\n' ' ')"
}
one small X=1 'cuda: a small fused single garment for racecheck' &
one small8 TRYON_CUDA_CLUSTER_BLOCKS=8 'cuda: a small fused single garment for racecheck' &
one paths X=1 'cuda: the fused and multi-kernel paths agree' &
one large X=1 'cuda: a garment too large for a block' &
(timeout 60 $L/test_cuda "cuda: the cluster's size follows TRYON_CUDA_CLUSTER_BLOCKS" -s > /tmp/size.log 2>&1; echo "size rc $?: $(grep -E 'test cases|All tests' /tmp/size.log)"; grep -A3 'cluster_blocks() >= 1' /tmp/size.log | head -4) &
wait
