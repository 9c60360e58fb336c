# libFuzzer target over the protocol readers (S-expressions, actions, trainer commands, perceptions, monitor
# messages, framing). CMake cannot mix compilers in one project, so clang++ is invoked directly on the few
# sources it needs; the rest of the build stays on the default compiler. fmt is linked as the system's
# shared library (built with g++ against libstdc++, which is also clang's default standard library here).
if(NOT KICKLAB_BUILD_FUZZ)
  return()
endif()

find_program(KICKLAB_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)
if(NOT KICKLAB_CLANGXX)
  message(STATUS "kicklab: clang++ not found, fuzz targets skipped")
  return()
endif()

# Does this clang have libFuzzer and the sanitizers? (Debian: package libclang-rt-<v>-dev.)
set(_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
file(MAKE_DIRECTORY ${_probe_dir})
file(WRITE ${_probe_dir}/probe.cpp
  "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
execute_process(
  COMMAND ${KICKLAB_CLANGXX} -fsanitize=fuzzer,address,undefined ${_probe_dir}/probe.cpp -o ${_probe_dir}/probe
  RESULT_VARIABLE _probe_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _probe_rc EQUAL 0)
  message(STATUS "kicklab: ${KICKLAB_CLANGXX} cannot link -fsanitize=fuzzer, fuzz targets skipped")
  return()
endif()
message(STATUS "kicklab: libFuzzer target fuzz_protocol with ${KICKLAB_CLANGXX}")

set(_src ${PROJECT_SOURCE_DIR}/src)
set(FUZZ_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/protocol_fuzzer.cpp
  ${_src}/sexp/reader.cpp
  ${_src}/sexp/number.cpp
  ${_src}/protocol/side.cpp
  ${_src}/protocol/framing.cpp
  ${_src}/protocol/perception.cpp
  ${_src}/protocol/action.cpp
  ${_src}/protocol/trainer.cpp
  ${_src}/protocol/monitor_decoder.cpp)
file(GLOB FUZZ_HEADERS ${_src}/sexp/*.hpp ${_src}/protocol/*.hpp)

set(_includes -I${_src})
foreach(_target Eigen3::Eigen fmt::fmt)
  get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
  foreach(_d IN LISTS _dirs)
    if(NOT _d STREQUAL "/usr/include")  # a system dir as -isystem breaks libstdc++'s #include_next
      list(APPEND _includes -isystem ${_d})
    endif()
  endforeach()
endforeach()

set(FUZZ_BINARY ${CMAKE_CURRENT_BINARY_DIR}/fuzz_protocol)
add_custom_command(
  OUTPUT ${FUZZ_BINARY}
  COMMAND ${KICKLAB_CLANGXX} -std=c++20 -O1 -g -fno-omit-frame-pointer
          -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -Wall -Wextra -Wno-unused-command-line-argument -DFMT_SHARED
          ${_includes} ${FUZZ_SOURCES} $<TARGET_FILE:fmt::fmt> -o ${FUZZ_BINARY}
  DEPENDS ${FUZZ_SOURCES} ${FUZZ_HEADERS}
  COMMENT "Building libFuzzer target fuzz_protocol with clang"
  VERBATIM)
add_custom_target(fuzz_protocol ALL DEPENDS ${FUZZ_BINARY})

# A bounded run: seeds from the rcssserver3d recordings (or built-in ones), 20 s, fails on any crash,
# sanitizer report or broken invariant.
add_test(NAME fuzz_protocol
  COMMAND ${CMAKE_COMMAND}
          -DFUZZER=${FUZZ_BINARY}
          -DSHARED_DIR=${KICKLAB_SHARED_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/run
          -DSECONDS=20
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
set_tests_properties(fuzz_protocol PROPERTIES TIMEOUT 180)
