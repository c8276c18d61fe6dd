# Eigen for `pip install .` (included before find_package(Eigen3) when SKBUILD is set).
#
# The system Eigen (e.g. Debian's libeigen3-dev) is used when CMake finds it. Otherwise, or when
# KINEMA_IGNORE_SYSTEM_EIGEN is ON (set by `make test` to test this path), Eigen comes from the
# cmeel-eigen wheel, a build requirement in pyproject.toml that installs Eigen's headers and CMake
# package under <site-packages>/cmeel.prefix.
option(KINEMA_IGNORE_SYSTEM_EIGEN "pip install: take Eigen from the cmeel-eigen wheel only" OFF)

if(NOT KINEMA_IGNORE_SYSTEM_EIGEN)
  find_package(Eigen3 3.4 QUIET NO_MODULE)
endif()

if(KINEMA_IGNORE_SYSTEM_EIGEN OR NOT Eigen3_FOUND)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
      "import os, sys; print(next(os.path.join(p, 'cmeel.prefix') for p in sys.path if os.path.isdir(os.path.join(p, 'cmeel.prefix', 'share', 'eigen3', 'cmake'))))"
    OUTPUT_VARIABLE _kinema_cmeel_prefix OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _kinema_cmeel_result ERROR_QUIET)
  if(NOT _kinema_cmeel_result EQUAL 0)
    message(FATAL_ERROR "kinema: no system Eigen 3.4 and no cmeel-eigen wheel in the build "
                        "environment (pip install cmeel-eigen, or apt-get install libeigen3-dev)")
  endif()
  unset(Eigen3_DIR CACHE)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE PATHS "${_kinema_cmeel_prefix}/share/eigen3/cmake"
               NO_DEFAULT_PATH)
  message(STATUS "kinema: Eigen from the cmeel-eigen wheel: ${Eigen3_DIR}")
else()
  message(STATUS "kinema: system Eigen: ${Eigen3_DIR}")
endif()
