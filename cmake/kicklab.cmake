# Shared helpers: one library per folder under src/, with sources picked up by glob so that a new file
# needs no CMake edit. Layering (which folder may include which) is checked by tests/layering.

function(kicklab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(KICKLAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# kicklab_library(NAME folder DEPS lib...)
function(kicklab_library name)
  cmake_parse_arguments(KL "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT srcs)
    add_library(kicklab_${name} INTERFACE)  # headers only so far
    target_include_directories(kicklab_${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(kicklab_${name} INTERFACE ${KL_DEPS})
    return()
  endif()
  add_library(kicklab_${name} STATIC ${srcs})
  target_include_directories(kicklab_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(kicklab_${name} PUBLIC ${KL_DEPS})
  target_compile_definitions(kicklab_${name} PUBLIC KICKLAB_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  kicklab_warnings(kicklab_${name})
endfunction()

# kicklab_test(NAME folder DEPS lib...): one gtest binary per tests/ folder.
function(kicklab_test name)
  cmake_parse_arguments(KL "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT srcs)
    return()  # a folder whose tests are still to come
  endif()
  add_executable(test_${name} ${srcs})
  target_link_libraries(test_${name} PRIVATE ${KL_DEPS} kicklab_testing GTest::gtest GTest::gtest_main)
  kicklab_warnings(test_${name})
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
