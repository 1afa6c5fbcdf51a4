# A project outside slipwalk that uses the installed package as its README says: find_package and
# one target_link_libraries line. Built twice by run.cmake: the core alone without OpenMP (so no
# HDF5, toml++ or OpenMP may be looked for), and with the io component.
cmake_minimum_required(VERSION 3.22)
project(slipwalk_consumer LANGUAGES CXX)
option(CONSUMER_IO "Use slipwalk::io too" OFF)

if(CONSUMER_IO)
  find_package(slipwalk 0.1 REQUIRED COMPONENTS io)
else()
  set(slipwalk_WITHOUT_OPENMP ON)
  find_package(slipwalk 0.1 REQUIRED)
  if(TARGET slipwalk::io OR DEFINED HDF5_FOUND OR DEFINED tomlplusplus_FOUND OR DEFINED OpenMP_FOUND)
    message(FATAL_ERROR "the core alone looked for the io component's dependencies or OpenMP")
  endif()
endif()

add_executable(consumer consumer.cpp)
# Compiled for this CPU, where fused multiply-adds exist: the core's bit-identity must then come
# from the -ffp-contract=off that slipwalk::core brings, not from a baseline CPU without them.
target_compile_options(consumer PRIVATE -march=native)
if(CONSUMER_IO)
  target_link_libraries(consumer PRIVATE slipwalk::io)
  target_compile_definitions(consumer PRIVATE CONSUMER_IO)
else()
  target_link_libraries(consumer PRIVATE slipwalk::core)
endif()
