#include "platform/wide_kernels.hpp"

#include "kenka/wind_grid.hpp"

namespace kenka {

bool wide_kernels_available() {
#if KENKA_AVX2_KERNELS
  return detail::cpu_has_avx2();
#else
  return false;
#endif
}

}  // namespace kenka
