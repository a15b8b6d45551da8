// A build for AVX2 (RODS_ISA, CMakeLists.txt) stops with a message, before any other code runs,
// on a CPU without it, instead of dying of an illegal instruction somewhere later. This file is
// compiled without AVX (apps/CMakeLists.txt), so the check itself runs anywhere.
#include <cstdio>
#include <cstdlib>

namespace {

#if defined(RODS_BUILT_FOR_AVX2)
// Priority 101: before the static initialisers of every other file of the program.
[[gnu::constructor(101)]] void refuseCpuWithoutAvx2() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return;
  std::fputs("rods: error: this build of rods uses AVX2 (RODS_ISA), which this CPU lacks; rebuild it here "
             "(cmake -DRODS_ISA=baseline, or auto) to run on this machine\n",
             stderr);
  std::_Exit(2);
}
#endif

}  // namespace
