#!/usr/bin/env bash
# Registers a thread and spilled bytes of the cloth solver's kernels, as
# ptxas reports them (-Xptxas -v) for the library's own build (sm_90): no
# GPU needed. Configures BUILD_DIR (default build-ptxas) with -Xptxas -v
# added, compiles libtryon_cuda's simulator there, and prints one line a
# kernel of the fused paths (batch and cluster) and of the per-element
# end-of-substep stages (JacobiSubstep, TetherCollide).
#   bash scripts/kernel_registers.sh [BUILD_DIR]
set -euo pipefail
B=${1:-build-ptxas}
mkdir -p "$B"
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_FLAGS="-Xptxas -v" > "$B/configure.log" 2>&1 ||
  { cat "$B/configure.log"; exit 1; }
# ptxas speaks only when it compiles: drop the object so that it does.
rm -f "$B"/backends/cuda/CMakeFiles/tryon_cuda.dir/src/cuda_simulator.cu.o
# One compile at a time: two would interleave their reports in the log.
cmake --build "$B" --target tryon_cuda -j1 > "$B/ptxas.log" 2>&1 || { tail -30 "$B/ptxas.log"; exit 1; }
python3 - "$B/ptxas.log" <<'EOF'
import re, subprocess, sys
kernel = None
properties_of = None
rows = {}
for line in open(sys.argv[1]):
    m = re.search(r"Compiling entry function '([^']+)'", line)
    if m:
        kernel = m.group(1)
        continue
    if kernel is None:
        continue
    # A function that a kernel calls out of line (__noinline__) has its own
    # properties after the kernel's: only the kernel's own count.
    m = re.search(r"Function properties for (\S+)", line)
    if m:
        properties_of = m.group(1)
        continue
    m = re.search(r"(\d+) bytes spill stores, (\d+) bytes spill loads", line)
    if m and properties_of == kernel:
        rows.setdefault(kernel, {})["spills"] = "%s / %s" % m.groups()
    m = re.search(r"Used (\d+) registers", line)
    if m:
        rows.setdefault(kernel, {})["registers"] = m.group(1)
if not rows:
    sys.exit("kernel_registers: ptxas reported no kernel in %s (was -Xptxas -v passed on?)" % sys.argv[1])
names = subprocess.run(["c++filt"], input="\n".join(rows), capture_output=True, text=True).stdout.split("\n")
print("registers | spill stores / loads (bytes) | kernel ((SolverStages)1: Gauss-Seidel, 2: Jacobi)")
shown = 0
for mangled, name in zip(rows, names):
    if not re.search(r"fused_kernel|cluster_kernel|JacobiSubstep|TetherCollide", name):
        continue
    shown += 1
    r = rows[mangled]
    # The kernel's name and the template arguments that tell them apart.
    short = re.sub(r"tryon::|cuda_detail::|\(anonymous namespace\)::", "", name)
    short = re.sub(r"\s+", " ", short)
    short = re.sub(r"^void ", "", short)
    short = re.sub(r">\(.*\)$", ">", short)  # the parameters repeat the template's
    print("%9s | %28s | %s" % (r.get("registers", "?"), r.get("spills", "?"), short))
if shown == 0:
    sys.exit("kernel_registers: none of the solver's kernels is among the %d that ptxas reported" % len(rows))
EOF
