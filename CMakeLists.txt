cmake_minimum_required(VERSION 3.22)
# The version is written here only: version.hpp, the package's version file and every output
# file's `version` attribute come from it.
project(slipwalk VERSION 0.1.0 LANGUAGES C CXX)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The static I/O libraries go into the Python module and, installed, into consumers' shared
# libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SlipwalkOptions)

# What to build. A project that takes slipwalk in with add_subdirectory or FetchContent gets
# the header-only core alone unless it asks for more, so it needs Eigen and nothing else.
option(SLIPWALK_BUILD_IO "Build the I/O library slipwalk::io (HDF5 files, TOML configs)" ${PROJECT_IS_TOP_LEVEL})
option(SLIPWALK_BUILD_APPS "Build the executables (scan_grid, find_fixed_points, walk, ...)" ${PROJECT_IS_TOP_LEVEL})
option(SLIPWALK_BUILD_TESTS "Build the tests (they need the apps)" ${PROJECT_IS_TOP_LEVEL})
foreach(needs_io SLIPWALK_BUILD_APPS SLIPWALK_BUILD_TESTS)
  if(${needs_io} AND NOT SLIPWALK_BUILD_IO)
    message(FATAL_ERROR "${needs_io} needs SLIPWALK_BUILD_IO")
  endif()
endforeach()
if(SLIPWALK_BUILD_TESTS AND NOT SLIPWALK_BUILD_APPS)
  message(FATAL_ERROR "SLIPWALK_BUILD_TESTS needs SLIPWALK_BUILD_APPS")
endif()

if(SLIPWALK_BUILD_TESTS)
  enable_testing()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# OpenMP gives the scan and the fixed-point searches their threads; the core compiles without
# it (one thread), so only the apps and the Python module require it.
if(SLIPWALK_BUILD_IO)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
else()
  find_package(OpenMP COMPONENTS CXX)
endif()
if(SLIPWALK_BUILD_IO)
  find_package(HDF5 REQUIRED COMPONENTS C HL)
  # Executables link HDF5's static archives where they are installed (Debian's libhdf5-dev has
  # them), and only the shared libraries they call: HDF5's shared library needs libcurl and some
  # thirty libraries more, for a network driver slipwalk never uses, whose loading cost every run
  # of an app about 9 ms of CPU time (a quarter of a short run's). The Python module keeps the
  # shared library, which h5py shares in its process.
  set(slipwalk_hdf5_shared ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
  set(slipwalk_hdf5_static)
  foreach(lib IN LISTS slipwalk_hdf5_shared)
    string(REGEX REPLACE "\\.so$" ".a" archive "${lib}")
    if(lib MATCHES "/libhdf5[^/]*\\.so$" AND EXISTS "${archive}")
      list(APPEND slipwalk_hdf5_static "${archive}")
    else()
      list(APPEND slipwalk_hdf5_static "${lib}")
    endif()
  endforeach()
  set(slipwalk_is_executable "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
  set(SLIPWALK_HDF5_LIBRARIES "$<IF:${slipwalk_is_executable},${slipwalk_hdf5_static},${slipwalk_hdf5_shared}>")
  add_link_options("$<${slipwalk_is_executable}:LINKER:--as-needed>")
  find_package(tomlplusplus 3 REQUIRED CONFIG)
  find_package(nlohmann_json 3 REQUIRED CONFIG) # the JSON of --json, in src/ only
  # The CVODE cross-check is optional: on where SUNDIALS is found. We link only its serial
  # targets; Debian's config also declares PETSc and hypre targets that name MPI::MPI_C without
  # finding MPI, which is harmless as long as nothing links them.
  if(NOT DEFINED SLIPWALK_WITH_CVODE OR SLIPWALK_WITH_CVODE)
    find_package(SUNDIALS 6.4 CONFIG QUIET COMPONENTS cvode nvecserial sunnonlinsolfixedpoint)
  endif()
  option(SLIPWALK_WITH_CVODE "Build the SUNDIALS CVODE cross-check" ${SUNDIALS_FOUND})
  if(SLIPWALK_WITH_CVODE AND NOT SUNDIALS_FOUND)
    message(FATAL_ERROR "SLIPWALK_WITH_CVODE needs SUNDIALS 6.4 or later (Debian: libsundials-dev)")
  endif()
  message(STATUS "CVODE cross-check (SLIPWALK_WITH_CVODE): ${SLIPWALK_WITH_CVODE}")
endif()
if(SLIPWALK_BUILD_APPS)
  find_package(CLI11 2.1 REQUIRED CONFIG)
  # MPI is optional: where it is found, scan_grid runs one scan over the processes of mpirun.
  if(NOT DEFINED SLIPWALK_WITH_MPI OR SLIPWALK_WITH_MPI)
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  option(SLIPWALK_WITH_MPI "Build scan_grid with MPI (mpirun -n N scan_grid)" ${MPI_CXX_FOUND})
  if(SLIPWALK_WITH_MPI AND NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "SLIPWALK_WITH_MPI needs MPI for C++ (Debian: libopenmpi-dev)")
  endif()
  message(STATUS "MPI for scan_grid (SLIPWALK_WITH_MPI): ${SLIPWALK_WITH_MPI}")
endif()

# The header-only core: the model, RK4, events, walker, stride map, grid and scan driver.
# -ffp-contract=off keeps a*b+c two roundings in every translation unit that includes it: GCC
# and Clang would otherwise fuse some of them into FMAs and not others, and the scalar walker
# and the lockstep batch of the scan must round alike to give bit-identical results. So it is
# part of the target's interface, and every consumer compiles with it. (The tangent's explicit
# fused multiply-adds, variational.hpp, round once everywhere.)
add_library(slipwalk_core INTERFACE)
add_library(slipwalk::core ALIAS slipwalk_core)
set_target_properties(slipwalk_core PROPERTIES EXPORT_NAME core)
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/slipwalk/version.hpp @ONLY)
target_include_directories(slipwalk_core INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                   $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                                   $<INSTALL_INTERFACE:include>)
target_compile_options(slipwalk_core INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)
target_compile_features(slipwalk_core INTERFACE cxx_std_20)
target_link_libraries(slipwalk_core INTERFACE Eigen3::Eigen)
# OpenMP in the build tree only: the installed package's config adds it where the consumer's
# compiler has it (cmake/slipwalkConfig.cmake.in).
if(OpenMP_CXX_FOUND)
  target_link_libraries(slipwalk_core INTERFACE $<BUILD_INTERFACE:OpenMP::OpenMP_CXX>)
endif()
# SIMD lanes only where the library computes right with this compiler and flags; the result is
# part of the core's interface, so the installed package carries it too.
include(SlipwalkSimd)
slipwalk_check_simd(SLIPWALK_SIMD_WORKS)
message(STATUS "SIMD lanes for the lockstep (std::experimental::simd): ${SLIPWALK_SIMD_WORKS}")
if(NOT SLIPWALK_SIMD_WORKS)
  target_compile_definitions(slipwalk_core INTERFACE SLIPWALK_SIMD=0)
endif()

if(SLIPWALK_BUILD_IO)
  add_subdirectory(src)
endif()
if(SLIPWALK_BUILD_APPS)
  add_subdirectory(apps)
endif()
# The Python module (python/), where pybind11 is found.
set(SLIPWALK_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python of the module and the tests (with numpy and xarray; for the tests pytest, matplotlib, h5py)")
if(SLIPWALK_BUILD_IO AND (NOT DEFINED SLIPWALK_BUILD_PYTHON OR SLIPWALK_BUILD_PYTHON))
  set(Python3_EXECUTABLE ${SLIPWALK_PYTHON})
  find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 QUIET CONFIG)
  endif()
endif()
set(python_default OFF)
if(PROJECT_IS_TOP_LEVEL AND pybind11_FOUND)
  set(python_default ON)
endif()
option(SLIPWALK_BUILD_PYTHON "Build the Python module slipwalk (pybind11; needs SLIPWALK_BUILD_IO)" ${python_default})
if(SLIPWALK_BUILD_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "SLIPWALK_BUILD_PYTHON needs SLIPWALK_BUILD_IO, pybind11 and the development files of "
                      "${SLIPWALK_PYTHON} (Debian: pybind11-dev python3-dev)")
endif()
message(STATUS "Python module (SLIPWALK_BUILD_PYTHON): ${SLIPWALK_BUILD_PYTHON}")
if(SLIPWALK_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SLIPWALK_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED CONFIG)
  add_subdirectory(tests)
endif()

include(SlipwalkInstall)
