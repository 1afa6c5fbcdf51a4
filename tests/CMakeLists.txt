# Catch2 tests under ctest: unit tests, numerical properties, regression, app tests.
include(Catch)

add_library(slipwalk_catch_main OBJECT main.cpp)
target_link_libraries(slipwalk_catch_main PUBLIC Catch2::Catch2)

# One executable per folder; every TEST_CASE becomes a ctest test named after it. HEAVY: some of
# its tests carry the Catch tag [heavy] (minutes under the sanitizers, seconds in Release): they
# are listed on their own with the ctest label heavy, which the sanitizer stage leaves out.
function(slipwalk_test name)
  cmake_parse_arguments(ARG "HEAVY" "" "SOURCES;LIBRARIES;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:slipwalk_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 slipwalk::core ${ARG_LIBRARIES})
  slipwalk_target_flags(${name})
  set(properties "")
  if(ARG_PROPERTIES)
    set(properties PROPERTIES ${ARG_PROPERTIES})
  endif()
  if(ARG_HEAVY)
    if("LABELS" IN_LIST ARG_PROPERTIES)
      message(FATAL_ERROR "slipwalk_test(${name}): HEAVY sets the labels of its heavy tests")
    endif()
    catch_discover_tests(${name} TEST_PREFIX "${name}: " TEST_SPEC "[heavy]" PROPERTIES ${ARG_PROPERTIES} LABELS heavy)
    catch_discover_tests(${name} TEST_PREFIX "${name}: " TEST_SPEC "~[heavy]" ${properties})
  else()
    catch_discover_tests(${name} TEST_PREFIX "${name}: " ${properties})
  endif()
endfunction()

slipwalk_test(unit_tests SOURCES unit/grid.cpp unit/model.cpp unit/guards.cpp unit/walker.cpp unit/lockstep.cpp
                           unit/config.cpp unit/trajectory.cpp unit/scan_compare.cpp unit/files.cpp
                           unit/input_files.cpp unit/parameters.cpp unit/json.cpp unit/walker_category.cpp LIBRARIES slipwalk_h5)
slipwalk_test(numeric_tests SOURCES numeric/rk4_order.cpp numeric/event_location.cpp numeric/energy.cpp
                             numeric/stride_map.cpp numeric/continuity.cpp numeric/variational.cpp numeric/flight.cpp HEAVY)

# Continuation of gait families and their bifurcations (the gait atlas).
slipwalk_test(continuation_tests SOURCES numeric/continuation.cpp HEAVY)
# The curve-following layer alone, on analytic curves: fast enough for the sanitizer stage.
slipwalk_test(curve_tests SOURCES numeric/curves.cpp)
slipwalk_test(gait_atlas_app_tests SOURCES apps/gait_atlas_app.cpp LIBRARIES slipwalk_h5)
target_compile_definitions(gait_atlas_app_tests PRIVATE SLIPWALK_GAIT_ATLAS="$<TARGET_FILE:gait_atlas>")
add_dependencies(gait_atlas_app_tests gait_atlas)

slipwalk_test(regression_tests SOURCES regression/seed_subset.cpp)
target_compile_definitions(regression_tests PRIVATE SLIPWALK_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Not a test: prints data/regression_seed_subset.csv (see its source).
add_executable(make_regression_reference regression/make_reference.cpp)
target_link_libraries(make_regression_reference PRIVATE slipwalk::core)
slipwalk_target_flags(make_regression_reference)

slipwalk_test(app_tests SOURCES apps/scan_grid_app.cpp apps/find_fixed_points_app.cpp apps/walk_app.cpp
                          apps/compare_scans_app.cpp apps/hardening_app.cpp LIBRARIES slipwalk_h5)
# On a full disk (a tmpfs it mounts, as root): exit code 77, "skipped", where it cannot mount one.
slipwalk_test(full_disk_tests SOURCES apps/full_disk.cpp PROPERTIES SKIP_RETURN_CODE 77)
foreach(test app_tests full_disk_tests)
  target_compile_definitions(${test} PRIVATE SLIPWALK_SCAN_GRID="$<TARGET_FILE:scan_grid>"
                                             SLIPWALK_FIND_FIXED_POINTS="$<TARGET_FILE:find_fixed_points>"
                                             SLIPWALK_WALK="$<TARGET_FILE:walk>"
                                             SLIPWALK_COMPARE_SCANS="$<TARGET_FILE:compare_scans>"
                                             SLIPWALK_WITH_CVODE=$<BOOL:${SLIPWALK_WITH_CVODE}>)
  add_dependencies(${test} scan_grid find_fixed_points walk compare_scans)
endforeach()

# scan_grid at scale: streaming, resume after SIGKILL and SIGTERM, any parameter as an axis; its
# journal against a second run and forged records.
slipwalk_test(scale_tests SOURCES apps/scan_scale_app.cpp apps/scan_journal_app.cpp)
target_compile_definitions(scale_tests PRIVATE SLIPWALK_SCAN_GRID="$<TARGET_FILE:scan_grid>"
                                               SLIPWALK_FIND_FIXED_POINTS="$<TARGET_FILE:find_fixed_points>"
                                               SLIPWALK_PYTHON="${SLIPWALK_PYTHON}"
                                               SLIPWALK_CHECK_AXES="${CMAKE_CURRENT_SOURCE_DIR}/apps/check_axes.py")
target_link_libraries(scale_tests PRIVATE slipwalk_io)
add_dependencies(scale_tests scan_grid find_fixed_points)
# The scan campaign in one process, kept in memory and streamed through its journal.
slipwalk_test(campaign_tests SOURCES apps/scan_campaign.cpp LIBRARIES slipwalk_team)

# scan_grid under mpirun (label mpi; the options OpenMPI needs as root, in a container and on 2
# cores are on the tests' own command lines, scan_mpi_app.cpp).
if(SLIPWALK_WITH_MPI AND MPIEXEC_EXECUTABLE)
  slipwalk_test(mpi_tests SOURCES apps/scan_mpi_app.cpp PROPERTIES LABELS mpi)
  target_compile_definitions(mpi_tests PRIVATE SLIPWALK_SCAN_GRID="$<TARGET_FILE:scan_grid>"
                                               SLIPWALK_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  target_link_libraries(mpi_tests PRIVATE slipwalk_io)
  add_dependencies(mpi_tests scan_grid)
endif()

# The CVODE cross-check, where built.
if(SLIPWALK_WITH_CVODE)
  slipwalk_test(cvode_tests SOURCES cross/cvode_walker.cpp cross/step_size_study.cpp cross/fixed_points.cpp
                LIBRARIES slipwalk_cvode)
  target_sources(app_tests PRIVATE apps/step_size_study_app.cpp)
  target_compile_definitions(app_tests PRIVATE SLIPWALK_STEP_SIZE_STUDY="$<TARGET_FILE:step_size_study>")
  add_dependencies(app_tests step_size_study)
endif()

# The plotting script, run headless by Python's unittest on files the apps make; a ctest test
# per test class of tests/plots/test_plots.py.
foreach(group ScanPlots StatusPlots WalkPlots FixedPointPlots AtlasPlots AxesPlots BadInput)
  add_test(NAME "plots: ${group}" COMMAND ${SLIPWALK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plots/test_plots.py -v ${group})
  set_tests_properties("plots: ${group}" PROPERTIES ENVIRONMENT
    "SLIPWALK_SCAN_GRID=$<TARGET_FILE:scan_grid>;SLIPWALK_FIND_FIXED_POINTS=$<TARGET_FILE:find_fixed_points>;SLIPWALK_WALK=$<TARGET_FILE:walk>;SLIPWALK_GAIT_ATLAS=$<TARGET_FILE:gait_atlas>;SLIPWALK_PLOT=${PROJECT_SOURCE_DIR}/apps/slipwalk_plot.py;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/matplotlib")
endforeach()

# The installed package, used by a project outside this tree as its README says
# (tests/package/run.cmake): installed into a scratch prefix, then built against and run.
set(python_install_dir "")
if(SLIPWALK_BUILD_PYTHON)
  set(python_install_dir ${SLIPWALK_PYTHON_INSTALL_DIR})
endif()
add_test(NAME "package: consumer"
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package "-DGENERATOR=${CMAKE_GENERATOR}"
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
                 "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                 -DPYTHON=${SLIPWALK_PYTHON} -DPYTHON_INSTALL_DIR=${python_install_dir}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run.cmake)
# libFuzzer targets (tests/fuzz): clang, with the sanitizers and coverage in CMAKE_CXX_FLAGS.
option(SLIPWALK_FUZZ "Build the libFuzzer targets (clang; see tests/fuzz/CMakeLists.txt)" OFF)
if(SLIPWALK_FUZZ)
  add_subdirectory(fuzz)
endif()

# The documentation (tests/docs/check_docs.py): each output README.md and docs/ show against what
# its command prints in this build, and each repository path they name. Label docs: the sanitizer
# and clang stages leave them out (their outputs are the default build's).
add_test(NAME "docs: shown outputs"
         COMMAND ${SLIPWALK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py outputs --build ${PROJECT_BINARY_DIR})
add_test(NAME "docs: paths" COMMAND ${SLIPWALK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py paths)
set_tests_properties("docs: shown outputs" "docs: paths" PROPERTIES LABELS docs)
