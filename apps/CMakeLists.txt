# Thin executables: parse arguments, call the library, report.
foreach(app scan_grid compare_scans)
  add_executable(${app} ${app}.cpp)
  target_link_libraries(${app} PRIVATE slipwalk_io)
  slipwalk_target_flags(${app})
endforeach()

# Needs the CVODE reference.
if(SLIPWALK_WITH_CVODE)
  add_executable(step_size_study step_size_study.cpp)
  target_link_libraries(step_size_study PRIVATE slipwalk_io)
  slipwalk_target_flags(step_size_study)
endif()
