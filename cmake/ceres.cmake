# kinema_find_ceres(): find_package(Ceres 2.1 QUIET), with the BLAS its targets link put right.
#
# Debian's libceres-dev was built against ATLAS: its CMake package lists ATLAS's Fortran BLAS
# (libf77blas.so, libatlas.so) beside libblas.so and liblapack.so, and the FindSuiteSparse it
# runs asks CMake's FindBLAS, which prefers ATLAS where it is installed. A program linked that way
# resolves dgemm_, dsyrk_, dtrsm_ and dgemv_ to libf77blas.so.3 for every library in it:
# CHOLMOD's supernodal factorisations and OpenBLAS's own LAPACK then ran ATLAS's kernels, whatever
# Debian's alternatives chose for libblas.so.3 (docs/design.md: OpenBLAS, which `make` installs).
# libblas.so.3 is the whole Fortran BLAS interface, so FindBLAS is asked for it (the generic
# vendor), the two ATLAS entries are dropped from Ceres's own list, and the alternatives decide.
macro(kinema_find_ceres)
  set(BLA_VENDOR Generic)
  find_package(Ceres 2.1 QUIET)
  if(TARGET Ceres::ceres)
    get_target_property(_kinema_ceres_libs Ceres::ceres INTERFACE_LINK_LIBRARIES)
    if(_kinema_ceres_libs)
      list(FILTER _kinema_ceres_libs EXCLUDE REGEX "/lib(f77blas|atlas)\\.so$")
      set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${_kinema_ceres_libs}")
    endif()
  endif()
endmacro()
