# The Python module `slipwalk` (pybind11) over the same core and I/O library as the apps, built
# with their flags (NO_EXTRAS: no link-time optimisation, which would compile the core apart
# from them), and its pytest suite. What its functions do is functions.cpp, an object library
# that the module and the benchmark's timing module share.
add_library(slipwalk_python_functions OBJECT functions.cpp xarray.cpp)
set_target_properties(slipwalk_python_functions PROPERTIES CXX_VISIBILITY_PRESET hidden)
target_link_libraries(slipwalk_python_functions PUBLIC pybind11::module slipwalk_io)
slipwalk_target_flags(slipwalk_python_functions)
pybind11_add_module(slipwalk_python MODULE NO_EXTRAS module.cpp)
set_target_properties(slipwalk_python PROPERTIES OUTPUT_NAME slipwalk LIBRARY_OUTPUT_DIRECTORY
                                                                      ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(slipwalk_python PRIVATE slipwalk_python_functions)
slipwalk_target_flags(slipwalk_python)

# Where `cmake --install` puts it, relative to the prefix: Debian's /usr/bin/python3 imports
# from /usr/local/lib/python3.X/dist-packages, so with the default prefix it needs no
# PYTHONPATH (README, "Python").
set(SLIPWALK_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where the Python module is installed, relative to the prefix")
install(TARGETS slipwalk_python LIBRARY DESTINATION ${SLIPWALK_PYTHON_INSTALL_DIR})

# The pytest suite (python/tests/), a ctest test per file, against the apps of this build; and
# the examples, run as a user runs them.
if(SLIPWALK_BUILD_TESTS)
  set(environment "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "SLIPWALK_SCAN_GRID=$<TARGET_FILE:scan_grid>"
                  "SLIPWALK_FIND_FIXED_POINTS=$<TARGET_FILE:find_fixed_points>" "SLIPWALK_WALK=$<TARGET_FILE:walk>"
                  "SLIPWALK_GAIT_ATLAS=$<TARGET_FILE:gait_atlas>"
                  "MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/matplotlib")
  foreach(suite model walk stride_map fixed_points scan locale parameters atlas json examples)
    add_test(NAME "python: ${suite}"
             COMMAND ${SLIPWALK_PYTHON} -m pytest -p no:cacheprovider -q ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${suite}.py)
    set_tests_properties("python: ${suite}" PROPERTIES ENVIRONMENT "${environment}")
  endforeach()
endif()

# Not installed: the C++ timings python/benchmark.py compares the module's calls with, of the
# module's own compiled functions (functions.cpp), so that the code timed is the same.
pybind11_add_module(slipwalk_timing MODULE NO_EXTRAS timing.cpp)
set_target_properties(slipwalk_timing PROPERTIES OUTPUT_NAME _slipwalk_timing LIBRARY_OUTPUT_DIRECTORY
                                                                               ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(slipwalk_timing PRIVATE slipwalk_python_functions)
slipwalk_target_flags(slipwalk_timing)
