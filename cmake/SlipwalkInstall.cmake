# Installation: the core's headers, the I/O library, the executables and the plotting script,
# and a CMake package, so that another project writes
#
#   find_package(slipwalk 0.1 REQUIRED)                  # the header-only core: needs Eigen only
#   target_link_libraries(app PRIVATE slipwalk::core)
#   find_package(slipwalk 0.1 REQUIRED COMPONENTS io)    # and the I/O library: HDF5, toml++
#   target_link_libraries(app PRIVATE slipwalk::io)
#
# The Python module installs itself (SlipwalkPython.cmake).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SLIPWALK_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/slipwalk
    CACHE STRING "Where the CMake package goes, relative to the prefix")

# Every header, include/slipwalk/io/ too: a consumer of the core alone includes none of io/.
install(DIRECTORY include/slipwalk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/slipwalk/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/slipwalk)
install(TARGETS slipwalk_core EXPORT slipwalkTargets)
install(EXPORT slipwalkTargets NAMESPACE slipwalk:: DESTINATION ${SLIPWALK_INSTALL_CMAKEDIR})

# The io component, in its own export set, so that loading the core does not need its
# dependencies.
if(SLIPWALK_BUILD_IO)
  set(io_targets slipwalk_io)
  if(SLIPWALK_WITH_CVODE)
    list(APPEND io_targets slipwalk_cvode)
  endif()
  install(TARGETS ${io_targets} EXPORT slipwalkIoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT slipwalkIoTargets NAMESPACE slipwalk:: DESTINATION ${SLIPWALK_INSTALL_CMAKEDIR})
endif()

if(SLIPWALK_BUILD_APPS)
  set(apps scan_grid find_fixed_points walk compare_scans)
  if(SLIPWALK_WITH_CVODE)
    list(APPEND apps step_size_study)
  endif()
  install(TARGETS ${apps} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(PROGRAMS apps/slipwalk_plot.py DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# What the config file needs to know of this build.
set(SLIPWALK_CONFIG_IO ${SLIPWALK_BUILD_IO})
set(SLIPWALK_CONFIG_CVODE ${SLIPWALK_WITH_CVODE})
configure_package_config_file(cmake/slipwalkConfig.cmake.in ${PROJECT_BINARY_DIR}/slipwalkConfig.cmake
                              INSTALL_DESTINATION ${SLIPWALK_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/slipwalkConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/slipwalkConfig.cmake ${PROJECT_BINARY_DIR}/slipwalkConfigVersion.cmake
        DESTINATION ${SLIPWALK_INSTALL_CMAKEDIR})
