# Compiled parts that touch C libraries: HDF5 files, configuration files, provenance, and the
# optional CVODE walker.

set(revision_header ${CMAKE_CURRENT_BINARY_DIR}/generated/slipwalk_revision.hpp)
add_custom_target(slipwalk_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${revision_header}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${revision_header}
  COMMENT "Recording the git revision")

# The CVODE walker and what needs it: only cvode_walker.cpp sees SUNDIALS, so its users need no
# SUNDIALS include.
if(SLIPWALK_WITH_CVODE)
  add_library(slipwalk_cvode STATIC cvode_walker.cpp step_size_study.cpp)
  target_include_directories(slipwalk_cvode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(slipwalk_cvode PUBLIC slipwalk::core
                                       PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint)
  slipwalk_target_flags(slipwalk_cvode)
endif()

add_library(slipwalk_io STATIC
  config.cpp
  fixed_points_file.cpp
  h5.cpp
  integrators.cpp
  output_file.cpp
  progress.cpp
  provenance.cpp
  scan_compare.cpp
  scan_file.cpp
  walk_file.cpp)
add_dependencies(slipwalk_io slipwalk_revision)
target_include_directories(slipwalk_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS}
                                        PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(slipwalk_io PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(slipwalk_io PUBLIC slipwalk::core ${HDF5_C_LIBRARIES} ${HDF5_HL_LIBRARIES}
                                         CLI11::CLI11 PRIVATE tomlplusplus::tomlplusplus)
target_compile_definitions(slipwalk_io PRIVATE SLIPWALK_WITH_CVODE=$<BOOL:${SLIPWALK_WITH_CVODE}>)
slipwalk_target_flags(slipwalk_io)
if(SLIPWALK_WITH_CVODE)
  target_link_libraries(slipwalk_io PUBLIC slipwalk_cvode)
endif()
