# The consumer test (ctest "package: consumer"): installs the build tree BUILD_DIR into a scratch
# prefix under WORK_DIR, then configures, builds and runs tests/package against it twice (the
# core alone without OpenMP, and with the io component), runs an installed executable, and, where
# the build has it, imports the installed Python module with PYTHONPATH set to its directory.
# Inputs: BUILD_DIR, SOURCE_DIR (tests/package), WORK_DIR, GENERATOR, CXX_COMPILER, LAUNCHER (may
# be empty), CXX_FLAGS and LINKER_FLAGS (the build's own, which a consumer of a sanitized build
# needs too; may be empty), PYTHON, PYTHON_INSTALL_DIR (empty without the module).
cmake_minimum_required(VERSION 3.22) # the policies of the project, for if() and quoted strings

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  message("$ ${ARGN}\n${out}")
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed (${status}): ${ARGN}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

function(expect_output text)
  string(FIND "${output}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected \"${text}\" in the output above")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

foreach(variant core io)
  set(build ${WORK_DIR}/${variant})
  set(io OFF)
  if(variant STREQUAL "io")
    set(io ON)
  endif()
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${build} -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
      -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
      "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
      -DCONSUMER_IO=${io})
  run(${CMAKE_COMMAND} --build ${build})
  execute_process(COMMAND ${build}/consumer WORKING_DIRECTORY ${build} RESULT_VARIABLE status
                  OUTPUT_VARIABLE output ERROR_VARIABLE output)
  message("$ ${build}/consumer\n${output}")
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "the consumer (${variant}) failed")
  endif()
  if(io)
    expect_output("OpenMP on")
  else()
    expect_output("OpenMP off")
  endif()
endforeach()

run(${prefix}/bin/walk --energy 839 --alpha 1.068 --y0 0.995 --steps 30)
expect_output("end: flight at t = 12.810173 s after 23 steps and 22 strides")

if(PYTHON_INSTALL_DIR)
  set(ENV{PYTHONPATH} ${prefix}/${PYTHON_INSTALL_DIR})
  # One statement a line: a semicolon would split the argument in two.
  run(${PYTHON} -c "import slipwalk\nprint(slipwalk.__file__)\nprint(slipwalk.walk(839, 1.068, steps=30).attrs['status'])")
  expect_output("${prefix}/${PYTHON_INSTALL_DIR}/slipwalk.")
  expect_output("flight")
endif()
