cmake_minimum_required(VERSION 3.21)  # 3.21: PROJECT_IS_TOP_LEVEL

# The version is written once, in VERSION; pyproject.toml reads the same file (scikit-build-core's
# regex metadata provider) and the Python package gets it from here (python/CMakeLists.txt).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION" _kinema_version LIMIT_COUNT 1 REGEX "^[0-9]+\\.[0-9]+\\.[0-9]+$")
if(NOT _kinema_version)
  message(FATAL_ERROR "VERSION must hold one line MAJOR.MINOR.PATCH")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION")
project(kinema VERSION ${_kinema_version} LANGUAGES CXX
        DESCRIPTION "Rotations, rigid transformations and their Lie groups")

# A plain `cmake -S . -B build` builds optimised: Release unless a build type is given
# (single-configuration generators only; multi-configuration ones choose at build time).
get_property(_kinema_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(PROJECT_IS_TOP_LEVEL AND NOT _kinema_multi_config AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release when none is given)" FORCE)
endif()

option(KINEMA_BUILD_TESTS "Build the C++ tests" ${PROJECT_IS_TOP_LEVEL})
option(KINEMA_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(KINEMA_BUILD_APPS "Build the kinema command-line program (needs Ceres and CLI11)" ${PROJECT_IS_TOP_LEVEL})
option(KINEMA_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)

option(KINEMA_WARNINGS_AS_ERRORS "Treat compiler warnings in the project's own targets as errors (make test)" OFF)

# Eigen, unless a parent project (add_subdirectory, FetchContent) already provides its target.
if(NOT TARGET Eigen3::Eigen)
  if(SKBUILD)  # pip install: the system Eigen, else the cmeel-eigen wheel
    include(python/cmake/eigen_fallback.cmake)
  endif()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()
include(GNUInstallDirs)

# The header-only core.
add_library(kinema INTERFACE)
add_library(kinema::kinema ALIAS kinema)
target_include_directories(kinema INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kinema INTERFACE cxx_std_17)
target_link_libraries(kinema INTERFACE Eigen3::Eigen)

# Warnings for the project's own targets (not imposed on consumers).
add_library(kinema_warnings INTERFACE)
target_compile_options(kinema_warnings INTERFACE -Wall -Wextra -Wpedantic
  # Clang (the sanitizer build) flags GoogleTest's own TYPED_TEST_SUITE macro under -Wpedantic.
  $<$<CXX_COMPILER_ID:Clang>:-Wno-gnu-zero-variadic-macro-arguments>
  $<$<BOOL:${KINEMA_WARNINGS_AS_ERRORS}>:-Werror>)

# The certified pose-graph solver (pgo/certify.hpp, docs/certified-pose-graph.md): its certificate's
# eigensolver is Spectra (libspectra-dev, header-only), its sparse Cholesky factorisations CHOLMOD
# (SuiteSparse, which Ceres uses too) where it is installed. Where KINEMA_SPECTRA_INCLUDE_DIR is
# found, kinema_use_certify(target) gives a target both (KINEMA_HAVE_SPECTRA, KINEMA_HAVE_CHOLMOD).
find_path(KINEMA_SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h)
find_path(KINEMA_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(KINEMA_CHOLMOD_LIBRARY cholmod)
function(kinema_use_certify target)
  if(NOT KINEMA_SPECTRA_INCLUDE_DIR)
    message(FATAL_ERROR "kinema_use_certify(${target}): Spectra not found (install libspectra-dev)")
  endif()
  target_include_directories(${target} PRIVATE ${KINEMA_SPECTRA_INCLUDE_DIR})
  target_compile_definitions(${target} PRIVATE KINEMA_HAVE_SPECTRA=1)
  if(KINEMA_CHOLMOD_INCLUDE_DIR AND KINEMA_CHOLMOD_LIBRARY)
    target_include_directories(${target} PRIVATE ${KINEMA_CHOLMOD_INCLUDE_DIR})
    target_link_libraries(${target} PRIVATE ${KINEMA_CHOLMOD_LIBRARY})
    target_compile_definitions(${target} PRIVATE KINEMA_HAVE_CHOLMOD=1)
  endif()
endfunction()

# CHOLMOD's OpenMP teams made dynamic around the pose-graph solves (include/kinema/pgo/openmp_teams.hpp,
# docs/pose-graph.md "Threads and CHOLMOD's OpenMP teams"): kinema_use_openmp(target) gives a
# target OpenMP and KINEMA_HAVE_OPENMP where the compiler has it.
find_package(OpenMP QUIET COMPONENTS CXX)
function(kinema_use_openmp target)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${target} PRIVATE OpenMP::OpenMP_CXX)
    target_compile_definitions(${target} PRIVATE KINEMA_HAVE_OPENMP=1)
  endif()
endfunction()

include(CMakePackageConfigHelpers)
install(DIRECTORY include/kinema DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS kinema EXPORT kinemaTargets)
install(EXPORT kinemaTargets NAMESPACE kinema:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kinema)
configure_package_config_file(cmake/kinemaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/kinemaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kinema)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/kinemaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kinemaConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/kinemaConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kinema)

if(KINEMA_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(KINEMA_BUILD_APPS)
  add_subdirectory(apps/kinema)
endif()
if(KINEMA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(KINEMA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SKBUILD)  # pip install . (scikit-build-core): the Python extension kinema._kinema
  add_subdirectory(python)
endif()
