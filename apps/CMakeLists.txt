# The apps' command lines, parsed and validated apart from their runs (<app>_command.cpp), so
# that the fuzz targets (tests/fuzz) call the very parsing the apps do.
add_library(slipwalk_commands STATIC walk_command.cpp find_fixed_points_command.cpp compare_scans_command.cpp
                                     scan_grid_command.cpp gait_atlas_command.cpp
                                     $<$<BOOL:${SLIPWALK_WITH_CVODE}>:step_size_study_command.cpp>)
target_include_directories(slipwalk_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slipwalk_commands PUBLIC slipwalk_cli)
slipwalk_target_flags(slipwalk_commands)

# Thin executables: parse arguments, call the library, report.
foreach(app scan_grid find_fixed_points walk compare_scans gait_atlas)
  add_executable(${app} ${app}.cpp)
  target_link_libraries(${app} PRIVATE slipwalk_commands)
  slipwalk_target_flags(${app})
endforeach()
target_link_libraries(scan_grid PRIVATE slipwalk_team)

# Not a test: prints how fast the scan, its kernel and the seed pipeline run (README, Performance).
# With Boost's headers (optional), it also times a straightforward Boost.Odeint loop beside ours.
add_executable(slipwalk_benchmark slipwalk_benchmark.cpp)
target_link_libraries(slipwalk_benchmark PRIVATE slipwalk_cli)
target_compile_definitions(slipwalk_benchmark PRIVATE SLIPWALK_SCAN_GRID="$<TARGET_FILE:scan_grid>"
                                                     SLIPWALK_FIND_FIXED_POINTS="$<TARGET_FILE:find_fixed_points>")
add_dependencies(slipwalk_benchmark scan_grid find_fixed_points)
slipwalk_target_flags(slipwalk_benchmark)
find_package(Boost 1.74 QUIET)
if(Boost_FOUND)
  target_compile_definitions(slipwalk_benchmark PRIVATE SLIPWALK_WITH_ODEINT)
  target_link_libraries(slipwalk_benchmark PRIVATE Boost::headers)
endif()

# Needs the CVODE reference.
if(SLIPWALK_WITH_CVODE)
  add_executable(step_size_study step_size_study.cpp)
  target_link_libraries(step_size_study PRIVATE slipwalk_commands)
  slipwalk_target_flags(step_size_study)
endif()
