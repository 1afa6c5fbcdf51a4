# libFuzzer targets (clang only): the experiment file, each app's command line, each file reader.
# Configure the whole build with the sanitizers and coverage in CMAKE_CXX_FLAGS, as .ci/run does:
#   -DCMAKE_CXX_COMPILER=clang++ -DSLIPWALK_FUZZ=ON
#   -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all"
# Each target runs as `fuzz_<name> tests/fuzz/corpus/<name>` (see .ci/fuzz), its seeds beside it.
add_library(slipwalk_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(slipwalk_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(slipwalk_fuzz_support PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(slipwalk_fuzz_support PUBLIC ${HDF5_C_LIBRARIES})
slipwalk_target_flags(slipwalk_fuzz_support)

function(slipwalk_fuzz_target name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE slipwalk_fuzz_support ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  slipwalk_target_flags(fuzz_${name})
endfunction()

slipwalk_fuzz_target(config fuzz_config.cpp slipwalk_io)

set(commands walk find_fixed_points compare_scans scan_grid gait_atlas)
set(walk_type WalkCommand)
set(find_fixed_points_type FindFixedPointsCommand)
set(compare_scans_type CompareScansCommand)
set(scan_grid_type ScanGridCommand)
set(gait_atlas_type GaitAtlasCommand)
set(step_size_study_type StepSizeStudyCommand)
if(SLIPWALK_WITH_CVODE)
  list(APPEND commands step_size_study)
endif()
foreach(app ${commands})
  slipwalk_fuzz_target(${app}_command fuzz_command_line.cpp slipwalk_commands)
  target_compile_definitions(fuzz_${app}_command PRIVATE COMMAND_HEADER="${app}_command.hpp"
                             COMMAND=${${app}_type} PARSE=parse_${app}_command PROGRAM="${app}")
endforeach()

foreach(kind scan walk fixed_points)
  slipwalk_fuzz_target(${kind}_file fuzz_file_reader.cpp slipwalk_io)
  target_compile_definitions(fuzz_${kind}_file PRIVATE READER_HEADER=<slipwalk/io/${kind}_file.hpp>
                             READ=read_${kind}_file)
endforeach()

# The atlas file, as Python's open_atlas checks it before xarray reads its groups.
slipwalk_fuzz_target(atlas_file fuzz_file_reader.cpp slipwalk_io)
target_compile_definitions(fuzz_atlas_file PRIVATE READER_HEADER=<slipwalk/io/atlas_file.hpp>
                           READ=check_atlas_file)

# The journal of a scan (<output>.partial), as --resume opens it.
slipwalk_fuzz_target(scan_journal fuzz_scan_journal.cpp slipwalk_io)
