include(GoogleTest)

# Replaces global operator new/delete with counting versions; linked only into
# the test programs that prove "the tick path allocates nothing".
add_library(cmracd_allocation_counter OBJECT support/allocation_counter.cpp)
target_include_directories(cmracd_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd_allocation_counter PRIVATE cmracd_warnings)

# cmracd_add_test(NAME SOURCES... LIBS libs...)
function(cmracd_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main cmracd_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(ident)
add_subdirectory(control)
add_subdirectory(hal)
add_subdirectory(config)
add_subdirectory(daemon)
add_subdirectory(tools)
add_subdirectory(e2e)

# The source tree's include rules (tests/layout/include_rules.cmake).
add_test(NAME layout.include_rules
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layout/include_rules.cmake)
