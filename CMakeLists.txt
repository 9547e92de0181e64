cmake_minimum_required(VERSION 3.25)
# C is needed by Cyclone DDS's idlc-generated sources.
project(poise VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# The robot's own build needs neither MuJoCo nor the offline tools.
option(POISE_WITH_SIM "Build the simulated robot and the tools that use it (MuJoCo)" ON)
option(POISE_WITH_TESTS "Build tests" ON)
option(POISE_WITH_BENCH "Build poise-bench (Google Benchmark)" ON)
option(POISE_TSAN "Build with ThreadSanitizer (for the lock-free stress tests)" OFF)

if(POISE_TSAN)
  add_compile_options(-fsanitize=thread -g -O1)
  add_link_options(-fsanitize=thread)
endif()

# Warnings are errors in the project's own code; link poise::warnings into every target of ours.
add_library(poise_warnings INTERFACE)
add_library(poise::warnings ALIAS poise_warnings)
target_compile_options(poise_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Werror>)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
if(POISE_WITH_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(POISE_WITH_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Adds every immediate subdirectory of the current source dir that has a CMakeLists.txt,
# in sorted order, so each part of the project owns its own build file.
function(poise_add_subdirs)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child}
       AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

# poise-bench is one executable; each part adds its benchmarks with
# target_sources(poise-bench PRIVATE ...) from its own CMakeLists.txt.
if(POISE_WITH_BENCH)
  add_executable(poise-bench tools/bench/bench_main.cpp)
  target_link_libraries(poise-bench PRIVATE benchmark::benchmark poise::warnings)
endif()

# Order matters only where a part links a library defined by another: rt, then drivers'
# interfaces, estimators, policy, ipc, tools, tests.
add_subdirectory(rt)
add_subdirectory(drivers)
add_subdirectory(estimators)
add_subdirectory(policy)
# The pipeline composes the parts (driver, estimator, policy), so it sits above them.
add_subdirectory(rt/pipeline)
add_subdirectory(ipc)
add_subdirectory(tools)
# poised links every part, so it comes after them all; until the estimator and the policy
# are in the tree it cannot be built.
if(TARGET poise_est_push AND TARGET poise_policy)
  add_subdirectory(rt/poised)
else()
  message(STATUS "poised: not built (estimators/push or policy/balance missing)")
endif()
if(POISE_WITH_TESTS)
  add_subdirectory(tests)
endif()
# Last: what is installed, once every program exists.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
add_subdirectory(deploy)
