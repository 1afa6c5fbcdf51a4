# Thin executables: parse arguments, call the library, report.
foreach(app scan_grid compare_scans)
  add_executable(${app} ${app}.cpp)
  target_link_libraries(${app} PRIVATE slipwalk_io)
  slipwalk_target_flags(${app})
endforeach()
