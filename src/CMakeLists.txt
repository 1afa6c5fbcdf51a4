# Compiled parts that touch C libraries: HDF5 files, configuration files, provenance, and the
# optional CVODE walker.

set(revision_header ${CMAKE_CURRENT_BINARY_DIR}/generated/slipwalk_revision.hpp)
add_custom_target(slipwalk_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${revision_header}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${revision_header}
  COMMENT "Recording the git revision")

# The CVODE walker and what needs it: only cvode_walker.cpp sees SUNDIALS, so its users need no
# SUNDIALS include.
if(SLIPWALK_WITH_CVODE)
  add_library(slipwalk_cvode STATIC cvode_walker.cpp step_size_study.cpp)
  target_link_libraries(slipwalk_cvode PUBLIC slipwalk::core
                                       PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint)
  set_target_properties(slipwalk_cvode PROPERTIES EXPORT_NAME cvode)
  slipwalk_target_flags(slipwalk_cvode)
endif()

add_library(slipwalk_io STATIC
  atlas_config.cpp
  atlas_file.cpp
  config.cpp
  dataset.cpp
  file_header.cpp
  fixed_points_file.cpp
  h5.cpp
  integrators.cpp
  json.cpp
  output_file.cpp
  progress.cpp
  provenance.cpp
  scan_compare.cpp
  scan_file.cpp
  scan_journal.cpp
  walk_file.cpp)
add_dependencies(slipwalk_io slipwalk_revision)
# Its public headers are include/slipwalk/io/ and name no HDF5 type; h5.hpp and
# file_header.hpp stay private here.
target_include_directories(slipwalk_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS}
                                               ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(slipwalk_io PRIVATE ${HDF5_DEFINITIONS})
# HDF5 by its library files, which the installed package records, so that its consumers need
# not find HDF5 (FindHDF5 wants the C language); OpenMP by name, as its scans are compiled here
# and an installed slipwalk::core has OpenMP only where the consumer asks for it.
target_link_libraries(slipwalk_io PUBLIC slipwalk::core PRIVATE "${SLIPWALK_HDF5_LIBRARIES}"
                                                          tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                                                          OpenMP::OpenMP_CXX)
set_target_properties(slipwalk_io PROPERTIES EXPORT_NAME io)
add_library(slipwalk::io ALIAS slipwalk_io)
target_compile_definitions(slipwalk_io PRIVATE SLIPWALK_WITH_CVODE=$<BOOL:${SLIPWALK_WITH_CVODE}>)
slipwalk_target_flags(slipwalk_io)
if(SLIPWALK_WITH_CVODE)
  target_link_libraries(slipwalk_io PUBLIC slipwalk_cvode)
endif()

# The apps' shared command-line pieces (cli.hpp, CLI11) and the HDF5 layer for the tests that
# inspect files directly: both private to this tree.
if(SLIPWALK_BUILD_APPS)
  add_library(slipwalk_cli INTERFACE)
  target_include_directories(slipwalk_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(slipwalk_cli INTERFACE slipwalk_io CLI11::CLI11)
endif()
# The processes of one scan (scan_team.hpp): MPI where built, else one process; and the scan
# that runs over them (scan_campaign.hpp). Only scan_grid links it, so MPI reaches nothing else.
if(SLIPWALK_BUILD_APPS)
  add_library(slipwalk_team STATIC scan_team.cpp scan_campaign.cpp)
  target_link_libraries(slipwalk_team PUBLIC slipwalk_cli PRIVATE $<$<BOOL:${SLIPWALK_WITH_MPI}>:MPI::MPI_CXX>)
  # The C API only: the C++ bindings (deprecated) would be one more library to load.
  target_compile_definitions(slipwalk_team PRIVATE SLIPWALK_WITH_MPI=$<BOOL:${SLIPWALK_WITH_MPI}> OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  slipwalk_target_flags(slipwalk_team)
endif()
add_library(slipwalk_h5 INTERFACE)
target_include_directories(slipwalk_h5 INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(slipwalk_h5 INTERFACE ${HDF5_DEFINITIONS})
target_link_libraries(slipwalk_h5 INTERFACE slipwalk_io "${SLIPWALK_HDF5_LIBRARIES}"
                                          nlohmann_json::nlohmann_json)
