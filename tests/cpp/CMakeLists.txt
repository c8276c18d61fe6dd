find_package(GTest REQUIRED)
find_package(Boost 1.71 QUIET)          # header-only Boost.Multiprecision: the 50-digit oracle
include(${PROJECT_SOURCE_DIR}/cmake/ceres.cmake)
kinema_find_ceres()  # ceres::Jet automatic differentiation

include(GoogleTest)

# What every test of this tree gets, set by `make` per build tree:
set(KINEMA_TEST_COMPILE_OPTIONS "" CACHE STRING
    "Extra compile options of the test programs (make test: -O1, which compiles them about 20% faster than -O2 and runs them as fast)")
set(KINEMA_TEST_LABELS "" CACHE STRING "Labels that every test of this build tree carries (the sanitizer build: sanitizer)")
set(KINEMA_TEST_TIMEOUT 300 CACHE STRING
    "Time limit of one test in seconds (a GoogleTest case, a script); the slowest takes about 15 s at -O1 on an idle core")

# kinema_test_properties(test [LABELS labels...] [TIMEOUT seconds]): the labels (and the tree's
# own) and the time limit of a test added with add_test.
function(kinema_test_properties test)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "TIMEOUT" "LABELS")
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT ${KINEMA_TEST_TIMEOUT})
  endif()
  set_tests_properties(${test} PROPERTIES LABELS "${arg_LABELS};${KINEMA_TEST_LABELS}" TIMEOUT ${arg_TIMEOUT})
endfunction()

# kinema_skip_test(name reason): a CTest entry that reports "skipped" with the reason.
function(kinema_skip_test name reason)
  message(WARNING "${name} skipped: ${reason}")
  # The reason is an argument of the script, not part of it, so that any text (an apostrophe, a
  # parenthesis) is printed as written.
  add_test(NAME ${name} COMMAND sh -c "echo \"SKIPPED: $1\"; exit 77" sh "${reason}")
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
  kinema_test_properties(${name} LABELS unit TIMEOUT 10)
endfunction()

# kinema_add_test(name sources... [LABELS labels...]): one GoogleTest executable, its tests
# registered with CTest (kinema_discover_tests).
function(kinema_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LABELS")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE kinema::kinema kinema_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${KINEMA_TEST_COMPILE_OPTIONS})
  set_property(TARGET ${name} PROPERTY KINEMA_TEST_LABELS ${arg_LABELS})
  kinema_discover_tests(${name})
endfunction()

# kinema_discover_tests(program [TEST_SUFFIX suffix] [PROPERTIES name value...]): the GoogleTest
# cases of `program` as CTest tests, each with the time limit and the labels: unit, the program's
# own (kinema_add_test's LABELS), ceres when it links Ceres, accuracy when it links
# Boost.Multiprecision (the 50-digit oracle), and the tree's. Registered at the end of this
# directory (cmake_language(DEFER)), once the program's libraries are all known.
function(kinema_discover_tests program)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "TEST_SUFFIX" "PROPERTIES")
  cmake_language(EVAL CODE
    "cmake_language(DEFER CALL _kinema_discover_tests [[${program}]] [[${arg_TEST_SUFFIX}]] [[${arg_PROPERTIES}]])")
endfunction()
function(_kinema_discover_tests program suffix properties)
  get_target_property(own_labels ${program} KINEMA_TEST_LABELS)
  get_target_property(libraries ${program} LINK_LIBRARIES)
  set(labels unit)
  if(own_labels)
    list(APPEND labels ${own_labels})
  endif()
  if("Ceres::ceres" IN_LIST libraries)
    list(APPEND labels ceres)
  endif()
  if("Boost::headers" IN_LIST libraries)
    list(APPEND labels accuracy)
  endif()
  list(APPEND labels ${KINEMA_TEST_LABELS})
  set(suffix_argument "")
  if(suffix)
    set(suffix_argument TEST_SUFFIX ${suffix})
  endif()
  set(test_list kinema_tests_${program}${suffix})
  gtest_discover_tests(${program} ${suffix_argument} TEST_LIST ${test_list} DISCOVERY_TIMEOUT 60
                       PROPERTIES ${properties} TIMEOUT ${KINEMA_TEST_TIMEOUT})
  # gtest_discover_tests passes no list (several labels) through PROPERTIES: a script that CTest
  # reads after the discovered tests sets them.
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${program}${suffix}_labels.cmake")
  file(WRITE "${script}"
       "foreach(test IN LISTS ${test_list})\n  set_tests_properties(\"\${test}\" PROPERTIES LABELS \"${labels}\")\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
endfunction()

# The layers of include/kinema (docs/design.md, "Layers"): no header includes a higher layer. The
# check runs on the headers and on docs/design.md's table, then on a tree that breaks the layers on
# purpose, where it must report each violation.
add_test(NAME header_layers
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
                 -DDESIGN_DOC=${PROJECT_SOURCE_DIR}/docs/design.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_header_layers.cmake)
set(kinema_layer_fixture_check ${CMAKE_COMMAND} -DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layer_check_fixture -P
                               ${CMAKE_CURRENT_SOURCE_DIR}/check_header_layers.cmake)
add_test(NAME header_layers_detects_an_upward_include COMMAND ${kinema_layer_fixture_check})
set_tests_properties(header_layers_detects_an_upward_include PROPERTIES PASS_REGULAR_EXPRESSION
                     "core/low.hpp \\(layer 0 core\\) includes kinema/groups/high.hpp of the higher layer 2 groups")
add_test(NAME header_layers_detects_an_include_of_a_forwarding_header COMMAND ${kinema_layer_fixture_check})
set_tests_properties(header_layers_detects_an_include_of_a_forwarding_header PROPERTIES PASS_REGULAR_EXPRESSION
                     "rotation/canonical.hpp includes kinema/old.hpp, a forwarding header")
add_test(NAME header_layers_detects_an_include_across_a_layer COMMAND ${kinema_layer_fixture_check})
set_tests_properties(header_layers_detects_an_include_across_a_layer PROPERTIES PASS_REGULAR_EXPRESSION
                     "kinematics/across.hpp includes kinema/geometry/beside.hpp: folders 'kinematics/' and 'geometry/' share layer 3")
foreach(test header_layers header_layers_detects_an_upward_include header_layers_detects_an_include_of_a_forwarding_header
             header_layers_detects_an_include_across_a_layer)
  kinema_test_properties(${test} LABELS layers TIMEOUT 60)
endforeach()

kinema_add_test(test_so3 test_so3.cpp)
kinema_add_test(test_euler test_euler.cpp)
# The batched conversions (Euler angles, rotation vectors), with std:: math and (where glibc has it) with libmvec.
# Their block loops run in the widest instruction set the CPU has (core/vector_math.hpp): the
# std:: build runs again with the AVX2 and the baseline loops, each bit for bit against the scalar
# core. Compiled as the Python module compiles them (-O3 in the optimised builds, where the loops
# are vectorised, which -O1 does not; -fno-math-errno, so that the square roots are vectorised too).
set(kinema_batch_options -fno-math-errno $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
kinema_add_test(test_batch_conversions test_batch_conversions.cpp)
target_compile_options(test_batch_conversions PRIVATE ${kinema_batch_options})
kinema_discover_tests(test_batch_conversions TEST_SUFFIX .std_avx2 PROPERTIES ENVIRONMENT KINEMA_VECTOR_MATH=avx2)
kinema_discover_tests(test_batch_conversions TEST_SUFFIX .baseline PROPERTIES ENVIRONMENT KINEMA_VECTOR_MATH=scalar)
include(${PROJECT_SOURCE_DIR}/cmake/libmvec.cmake)
if(KINEMA_HAVE_GLIBC_LIBMVEC)
  kinema_add_test(test_batch_conversions_libmvec test_batch_conversions.cpp)
  target_compile_options(test_batch_conversions_libmvec PRIVATE ${kinema_batch_options})
  kinema_use_libmvec(test_batch_conversions_libmvec)
  # Again with the AVX2 routines (the default is the widest the CPU has, AVX-512 on some).
  kinema_discover_tests(test_batch_conversions_libmvec TEST_SUFFIX .avx2 PROPERTIES ENVIRONMENT KINEMA_VECTOR_MATH=avx2)
else()
  kinema_skip_test(test_batch_conversions_libmvec "${KINEMA_LIBMVEC_MISSING}")
endif()
kinema_add_test(test_quaternion test_quaternion.cpp)
# The generic group suite (group_suite.hpp), one file per group so that they compile in parallel
# (test_group_<name>.cpp, found by name: a new group's file needs no line here), and the distances
# and means of geometry/geometry.hpp.
file(GLOB kinema_group_suite_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_group_*.cpp)
kinema_add_test(test_groups test_groups.cpp ${kinema_group_suite_sources} test_geometry.cpp)
kinema_add_test(test_jacobians test_jacobians.cpp)
if(Boost_FOUND)  # Jl against its closed form in 50 digits
  target_link_libraries(test_jacobians PRIVATE Boost::headers)
  target_compile_definitions(test_jacobians PRIVATE KINEMA_HAVE_BOOST_MULTIPRECISION=1)
endif()
# Every operation returns the same bits with and without Jacobians (docs/jacobians.md).
kinema_add_test(test_jacobian_values test_jacobian_values.cpp)

if(Boost_FOUND)
  kinema_add_test(test_accuracy test_accuracy.cpp)
  target_link_libraries(test_accuracy PRIVATE Boost::headers)
else()
  kinema_skip_test(test_accuracy "Boost.Multiprecision not found (install libboost-dev)")
endif()

if(Ceres_FOUND)
  kinema_add_test(test_jet test_jet.cpp)
  target_link_libraries(test_jet PRIVATE Ceres::ceres)
  kinema_add_test(test_jacobians_jet test_jacobians_jet.cpp)
  target_link_libraries(test_jacobians_jet PRIVATE Ceres::ceres)
else()
  kinema_skip_test(test_jet "Ceres >= 2.1 not found (install libceres-dev)")
  kinema_skip_test(test_jacobians_jet "Ceres >= 2.1 not found (install libceres-dev)")
endif()

add_test(NAME install_and_consume
         COMMAND ${CMAKE_SOURCE_DIR}/tests/install/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
kinema_test_properties(install_and_consume LABELS install)

# Kinematics (rates, attitude and twist integration) and frame-checked poses.
kinema_add_test(test_kinematics_rates test_kinematics_rates.cpp)
kinema_add_test(test_kinematics_integration test_kinematics_integration.cpp)
kinema_add_test(test_kinematics_twist test_kinematics_twist.cpp)
kinema_add_test(test_frames test_frames.cpp)
add_subdirectory(compile_fail)          # frame mismatches must not compile

# Pose graphs: g2o I/O and whitening (no Ceres), Ceres manifolds/residuals and the optimiser.
kinema_add_test(test_g2o test_g2o.cpp LABELS io)
target_compile_definitions(test_g2o PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(Ceres_FOUND)
  kinema_add_test(test_ceres_residuals test_ceres_residuals.cpp)
  target_link_libraries(test_ceres_residuals PRIVATE Ceres::ceres)
  if(TARGET GTest::gmock)  # Ceres's manifold_test_utils.h needs gMock (libgmock-dev)
    target_link_libraries(test_ceres_residuals PRIVATE GTest::gmock)
    target_compile_definitions(test_ceres_residuals PRIVATE KINEMA_HAVE_GMOCK=1)
  endif()
  kinema_add_test(test_pgo test_pgo.cpp)
  target_link_libraries(test_pgo PRIVATE Ceres::ceres)
  target_compile_definitions(test_pgo PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  kinema_use_openmp(test_pgo)  # ScopedOpenMPTeams
  # Robust costs (GNC, Huber, Cauchy), files of edges only, components, iteration caps.
  kinema_add_test(test_pgo_robust test_pgo_robust.cpp)
  target_link_libraries(test_pgo_robust PRIVATE Ceres::ceres)
  kinema_add_test(test_pgo_covariance test_pgo_covariance.cpp)
  target_link_libraries(test_pgo_covariance PRIVATE Ceres::ceres)
  target_compile_definitions(test_pgo_covariance PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Sim(3) graphs: g2o's VERTEX_SIM3:EXPMAP / EDGE_SIM3:EXPMAP and their optimisation.
  kinema_add_test(test_pgo_sim3 test_pgo_sim3.cpp LABELS io)
  target_link_libraries(test_pgo_sim3 PRIVATE Ceres::ceres)
  # Certified optimisation (SE-Sync's relaxation): the certificate's eigensolver is Spectra (libspectra-dev).
  if(KINEMA_SPECTRA_INCLUDE_DIR)
    kinema_add_test(test_pgo_certify test_pgo_certify.cpp)
    target_link_libraries(test_pgo_certify PRIVATE Ceres::ceres)
    target_compile_definitions(test_pgo_certify PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    kinema_use_certify(test_pgo_certify)
  else()
    kinema_skip_test(test_pgo_certify "Spectra not found (install libspectra-dev)")
  endif()
else()
  kinema_skip_test(test_ceres_residuals "Ceres >= 2.1 not found (install libceres-dev)")
  kinema_skip_test(test_pgo "Ceres >= 2.1 not found (install libceres-dev)")
  kinema_skip_test(test_pgo_robust "Ceres >= 2.1 not found (install libceres-dev)")
  kinema_skip_test(test_pgo_covariance "Ceres >= 2.1 not found (install libceres-dev)")
  kinema_skip_test(test_pgo_sim3 "Ceres >= 2.1 not found (install libceres-dev)")
  kinema_skip_test(test_pgo_certify "Ceres >= 2.1 not found (install libceres-dev)")
endif()

# Reliability: the TUM/KITTI/EuRoC readers and the fuzzers' regression inputs (fuzz/); bad input
# at every public entry point.
kinema_add_test(test_trajectory_io test_trajectory_io.cpp)
target_compile_definitions(test_trajectory_io PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
kinema_add_test(test_bad_input test_bad_input.cpp)

# The examples (examples/, built with KINEMA_BUILD_EXAMPLES) run to completion: what they print is
# read by people, their exit status by this test.
foreach(example kinema_demo_rotations kinema_example_imu_integration)
  if(TARGET ${example})
    add_test(NAME ${example} COMMAND ${example})
    kinema_test_properties(${example} LABELS example TIMEOUT 60)
  endif()
endforeach()

# The `kinema pgo` program (built when Ceres and CLI11 are found).
if(TARGET kinema_cli)
  add_test(NAME kinema_pgo_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_pgo_cli.sh $<TARGET_FILE:kinema_cli>)
  kinema_test_properties(kinema_pgo_cli LABELS cli ceres)
endif()

# SciPy-compatible features of the core: unit norm after every
# operation, and the conversions, groups and interpolators SciPy's Rotation/RigidTransform have.
kinema_add_test(test_unit_norm test_unit_norm.cpp)
if(Ceres_FOUND)  # the Jet instantiations
  target_link_libraries(test_unit_norm PRIVATE Ceres::ceres)
  target_compile_definitions(test_unit_norm PRIVATE KINEMA_HAVE_CERES=1)
endif()
kinema_add_test(test_matrix_to_quaternion test_matrix_to_quaternion.cpp)
if(Boost_FOUND)  # the 50-digit oracle
  target_link_libraries(test_matrix_to_quaternion PRIVATE Boost::headers)
  target_compile_definitions(test_matrix_to_quaternion PRIVATE KINEMA_HAVE_BOOST=1)
endif()
kinema_add_test(test_davenport test_davenport.cpp)
kinema_add_test(test_pow test_pow.cpp)
if(Ceres_FOUND)  # the Jacobians against ceres::Jet
  target_link_libraries(test_pow PRIVATE Ceres::ceres)
  target_compile_definitions(test_pow PRIVATE KINEMA_HAVE_CERES=1)
endif()
kinema_add_test(test_dual_quaternion test_dual_quaternion.cpp)
kinema_add_test(test_point_groups test_point_groups.cpp)
kinema_add_test(test_chordal_mean test_chordal_mean.cpp)
kinema_add_test(test_rotation_spline test_rotation_spline.cpp)
# Trajectory evaluation (include/kinema/traj/): alignment, association, APE/RPE, the KITTI metric.
kinema_add_test(test_traj test_traj.cpp)
target_compile_definitions(test_traj PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
kinema_add_test(test_traj_kitti test_traj_kitti.cpp)
target_compile_definitions(test_traj_kitti PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET kinema_cli)
  add_test(NAME kinema_eval_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_eval_cli.sh $<TARGET_FILE:kinema_cli>)
  kinema_test_properties(kinema_eval_cli LABELS cli)
endif()

# Uncertainty propagation (geometry/uncertainty.hpp) over every group: against Monte Carlo
# (test_uncertainty.cpp) and its exact properties (test_uncertainty_properties.cpp and
# test_uncertainty_compounding.cpp, one typed suite in two halves that compile in parallel). The Monte Carlo
# file is compiled at -O2 in the optimised builds, where GCC inlines Eigen's small fixed-size
# products (-O1 does not): it spends its time in loops of 10⁵ draws.
kinema_add_test(test_uncertainty test_uncertainty.cpp test_uncertainty_properties.cpp test_uncertainty_compounding.cpp)
set_source_files_properties(test_uncertainty.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release,RelWithDebInfo>:-O2>")
if(Ceres_FOUND)  # the Jet instantiation
  target_link_libraries(test_uncertainty PRIVATE Ceres::ceres)
  target_compile_definitions(test_uncertainty PRIVATE KINEMA_HAVE_CERES=1)
endif()
