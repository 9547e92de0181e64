# libFuzzer targets for every parser of bytes from a device. Built only with clang and
# POISE_FUZZ=ON (tests/fuzz/run.sh does that in its own build directory, with the whole
# build instrumented by -fsanitize=fuzzer-no-link,address,undefined).
option(POISE_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(POISE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "POISE_FUZZ needs clang (libFuzzer); fuzz targets not built")
  else()
    set(poise_fuzz_targets
      fuzz_legacy=poise::current_board
      fuzz_framed=poise::current_board
      fuzz_ssc32_reply=poise::ssc32
      fuzz_dxl_status=poise::dynamixel)
    foreach(entry IN LISTS poise_fuzz_targets)
      string(REPLACE "=" ";" parts ${entry})
      list(GET parts 0 name)
      list(GET parts 1 lib)
      add_executable(${name} ${name}.cpp)
      target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -g)
      target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
      target_link_libraries(${name} PRIVATE ${lib} poise::warnings)
    endforeach()
  endif()
endif()
