# Thin executables: parse arguments, call the library, report.
foreach(app scan_grid find_fixed_points walk compare_scans gait_atlas)
  add_executable(${app} ${app}.cpp)
  target_link_libraries(${app} PRIVATE slipwalk_cli)
  slipwalk_target_flags(${app})
endforeach()

# Not a test: prints how fast the scan, its kernel and the seed pipeline run (README, Performance).
# With Boost's headers (optional), it also times a straightforward Boost.Odeint loop beside ours.
add_executable(slipwalk_benchmark slipwalk_benchmark.cpp)
target_link_libraries(slipwalk_benchmark PRIVATE slipwalk_cli)
slipwalk_target_flags(slipwalk_benchmark)
find_package(Boost 1.74 QUIET)
if(Boost_FOUND)
  target_compile_definitions(slipwalk_benchmark PRIVATE SLIPWALK_WITH_ODEINT)
  target_link_libraries(slipwalk_benchmark PRIVATE Boost::headers)
endif()

# Needs the CVODE reference.
if(SLIPWALK_WITH_CVODE)
  add_executable(step_size_study step_size_study.cpp)
  target_link_libraries(step_size_study PRIVATE slipwalk_cli)
  slipwalk_target_flags(step_size_study)
endif()
