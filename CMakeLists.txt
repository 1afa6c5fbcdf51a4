cmake_minimum_required(VERSION 3.22)
project(slipwalk VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SlipwalkOptions)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(CLI11 2.1 REQUIRED CONFIG)
find_package(tomlplusplus 3 REQUIRED CONFIG)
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

# The header-only core: the model, RK4, events, walker, stride map, grid and scan driver.
add_library(slipwalk_core INTERFACE)
add_library(slipwalk::core ALIAS slipwalk_core)
target_include_directories(slipwalk_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slipwalk_core INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_features(slipwalk_core INTERFACE cxx_std_20)
include(SlipwalkSimd)
slipwalk_check_simd(SLIPWALK_SIMD_WORKS)
message(STATUS "SIMD lanes for the lockstep (std::experimental::simd): ${SLIPWALK_SIMD_WORKS}")
if(NOT SLIPWALK_SIMD_WORKS)
  target_compile_definitions(slipwalk_core INTERFACE SLIPWALK_SIMD=0)
endif()

add_subdirectory(src)
add_subdirectory(apps)

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED CONFIG)
  add_subdirectory(tests)
endif()
