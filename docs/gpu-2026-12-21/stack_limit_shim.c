/* A probe of the cluster path's racecheck failure: loaded with LD_PRELOAD,
 * it sets the primary context's stack limit (CU_LIMIT_STACK_SIZE) to
 * TRYON_PROBE_STACK bytes a thread before the program's CUDA runtime
 * starts, so that a run under racecheck shows whether a larger stack
 * changes the failure. The runtime is linked statically into the library,
 * so the limit is set through the driver, on the context both share.
 *   cc -O2 -shared -fPIC -o stack_limit_shim.so stack_limit_shim.c -lcuda
 */
#include <cuda.h>
#include <stdio.h>
#include <stdlib.h>

__attribute__((constructor)) static void set_stack_limit(void) {
  const char* bytes = getenv("TRYON_PROBE_STACK");
  if (!bytes) return;
  CUdevice device;
  CUcontext context;
  size_t before = 0, after = 0;
  if (cuInit(0) != CUDA_SUCCESS || cuDeviceGet(&device, 0) != CUDA_SUCCESS ||
      cuDevicePrimaryCtxRetain(&context, device) != CUDA_SUCCESS || cuCtxPushCurrent(context) != CUDA_SUCCESS) {
    fprintf(stderr, "stack_limit_shim: no CUDA context\n");
    return;
  }
  cuCtxGetLimit(&before, CU_LIMIT_STACK_SIZE);
  const CUresult set = cuCtxSetLimit(CU_LIMIT_STACK_SIZE, (size_t)strtoul(bytes, NULL, 10));
  cuCtxGetLimit(&after, CU_LIMIT_STACK_SIZE);
  fprintf(stderr, "stack_limit_shim: stack %zu -> %zu bytes a thread (%s)\n", before, after,
          set == CUDA_SUCCESS ? "set" : "not set");
  cuCtxPopCurrent(&context);
}
