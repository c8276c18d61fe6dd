# The `kinema` command-line program (subcommands `pgo` and `eval`). Needs Ceres >= 2.1 and CLI11.

# pip install . (scikit-build-core) puts the program and its plotting script into the Python
# package as kinema/bin/, where the `kinema` console script (python/kinema/_cli.py) runs it.
# KINEMA_PREBUILT_PROGRAM names a program already built from these sources (`make` passes the
# one of its build/ tree), which the package then installs instead of compiling it again.
set(KINEMA_PREBUILT_PROGRAM "" CACHE FILEPATH
    "pip install: an already built kinema program to install into the package instead of building it")
if(SKBUILD AND KINEMA_PREBUILT_PROGRAM)
  if(NOT EXISTS "${KINEMA_PREBUILT_PROGRAM}")
    message(FATAL_ERROR "KINEMA_PREBUILT_PROGRAM: ${KINEMA_PREBUILT_PROGRAM} does not exist")
  endif()
  message(STATUS "kinema program: installing the prebuilt ${KINEMA_PREBUILT_PROGRAM}")
  install(PROGRAMS "${KINEMA_PREBUILT_PROGRAM}" DESTINATION kinema/bin RENAME kinema COMPONENT python)
  install(FILES plot_pgo.py plot_eval.py DESTINATION kinema/bin COMPONENT python)
  return()
endif()

include(${PROJECT_SOURCE_DIR}/cmake/ceres.cmake)
kinema_find_ceres()
find_package(CLI11 CONFIG QUIET)
if(NOT Ceres_FOUND OR NOT CLI11_FOUND)
  message(WARNING "kinema program not built: needs Ceres >= 2.1 (libceres-dev) and CLI11 (libcli11-dev)")
  return()
endif()

add_executable(kinema_cli main.cpp pgo.cpp eval.cpp)
set_target_properties(kinema_cli PROPERTIES OUTPUT_NAME kinema)
target_link_libraries(kinema_cli PRIVATE kinema::kinema kinema_warnings Ceres::ceres CLI11::CLI11)
# The plotting script, found beside the sources in the build tree; installed copies use the
# share/ path (or $KINEMA_PLOT_SCRIPT).
target_compile_definitions(kinema_cli PRIVATE
  KINEMA_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_pgo.py"
  KINEMA_EVAL_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_eval.py")
# `kinema pgo --certify` (docs/certified-pose-graph.md): the certificate's eigensolver is Spectra.
if(KINEMA_SPECTRA_INCLUDE_DIR)
  kinema_use_certify(kinema_cli)
else()
  message(WARNING "kinema pgo --certify not built: needs Spectra (libspectra-dev)")
endif()
kinema_use_openmp(kinema_cli)  # CHOLMOD's OpenMP teams (kinema/pgo/openmp_teams.hpp)
install(TARGETS kinema_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_pgo.py plot_eval.py DESTINATION ${CMAKE_INSTALL_DATADIR}/kinema)

if(SKBUILD)
  install(TARGETS kinema_cli RUNTIME DESTINATION kinema/bin COMPONENT python)
  install(FILES plot_pgo.py plot_eval.py DESTINATION kinema/bin COMPONENT python)
endif()
