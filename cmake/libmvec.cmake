# kinema_use_libmvec(target): compiles `target` with KINEMA_USE_LIBMVEC and links glibc's vector
# math library when glibc has the variants core/vector_math.hpp calls (x86-64, glibc 2.35+: atan2
# and hypot) and the compiler is GCC (KINEMA_HAVE_GLIBC_LIBMVEC says whether both hold; if not,
# KINEMA_LIBMVEC_MISSING says why). Clang 14 passes the __m256d/__m512d arguments of these calls
# in memory in a translation unit compiled for baseline x86-64, whatever the target attribute of
# the caller, where libmvec reads them from registers (core/vector_math.hpp).
include_guard(GLOBAL)
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LIBRARIES mvec)
check_cxx_source_compiles("
#include <immintrin.h>
extern \"C\" __attribute__((target(\"avx2\"))) __m256d _ZGVdN4vv_atan2(__m256d, __m256d);
__attribute__((target(\"avx2\"))) int main() {
  volatile __m256d x = _ZGVdN4vv_atan2(_mm256_set1_pd(1), _mm256_set1_pd(1));
  (void)x;
  return 0;
}" KINEMA_HAVE_GLIBC_LIBMVEC)
unset(CMAKE_REQUIRED_LIBRARIES)
if(NOT KINEMA_HAVE_GLIBC_LIBMVEC)
  set(KINEMA_LIBMVEC_MISSING "glibc's libmvec with atan2/hypot (x86-64, glibc 2.35+) not found")
elseif(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(KINEMA_HAVE_GLIBC_LIBMVEC OFF)
  set(KINEMA_LIBMVEC_MISSING "Clang passes libmvec's vector arguments in memory, not in registers (cmake/libmvec.cmake)")
endif()

function(kinema_use_libmvec target)
  if(KINEMA_HAVE_GLIBC_LIBMVEC)
    target_compile_definitions(${target} PRIVATE KINEMA_USE_LIBMVEC=1)
    target_link_libraries(${target} PRIVATE mvec)
  endif()
endfunction()
