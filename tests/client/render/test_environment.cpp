// The render tests' process environment, set from inside: Mesa's shader cache stays out of
// ~/.cache, and under AddressSanitizer the leak check is off, for Mesa (llvmpipe) keeps
// allocations to the end of the process that are not ours to answer for. (ctest's ENVIRONMENT
// cannot carry several variables through gtest_discover_tests.)
#include <cstdlib>

extern "C" const char* __asan_default_options() {
  return "detect_leaks=0";
}

namespace {
const int kMesaCacheOff = [] { return setenv("MESA_SHADER_CACHE_DISABLE", "true", 0); }();
}  // namespace
