# Tests of the command-line tools in tools/.
cmracd_add_test(tools_csv_tests
  SOURCES
    csv_series_test.cpp
    bundled_data_test.cpp
  LIBS cmracd_csv_series cmracd_ident)
target_compile_definitions(tools_csv_tests PRIVATE CMRACD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# cmracd-ident end to end: exit status and the lines that matter.
# expect_exit.cmake runs COMMAND and checks its exit code and output.
set(demo $<TARGET_FILE:cmracd-ident>)
set(expect_exit ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set(data ${PROJECT_SOURCE_DIR}/data/water_brake_prbs.csv)

add_test(NAME tools.ident_demo.bundled_file
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=0 "-DEXPECT_OUTPUT=A\\(q\\) = 1 - 1\\.[67][0-9]* \\(\\+-"
          "-DCOMMAND=${demo};${data}" -P ${expect_exit})
add_test(NAME tools.ident_demo.help
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=0 -DEXPECT_OUTPUT=usage: "-DCOMMAND=${demo};--help" -P ${expect_exit})
add_test(NAME tools.ident_demo.bad_argument
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=2 "-DEXPECT_OUTPUT=--na expects an integer"
          "-DCOMMAND=${demo};--na;two;${data}" -P ${expect_exit})
add_test(NAME tools.ident_demo.unknown_option
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=2 "-DEXPECT_OUTPUT=unknown option '--frobnicate'"
          "-DCOMMAND=${demo};--frobnicate;${data}" -P ${expect_exit})
add_test(NAME tools.ident_demo.missing_file
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=2 "-DEXPECT_OUTPUT=no_such_file.csv: cannot open"
          "-DCOMMAND=${demo};no_such_file.csv" -P ${expect_exit})
add_test(NAME tools.ident_demo.malformed_file
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=2 "-DEXPECT_OUTPUT=malformed.csv:4: field 'u' \\(column 2\\) is not a finite number"
          "-DCOMMAND=${demo};${CMAKE_CURRENT_SOURCE_DIR}/malformed.csv" -P ${expect_exit})
add_test(NAME tools.ident_demo.batch_only_orders
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=0 "-DEXPECT_OUTPUT=na=3, nb=2, nk=1 is batch-only"
          "-DCOMMAND=${demo};--na;3;${data}" -P ${expect_exit})

# The shipped water-brake profiles' identifier prior against `cmracd-ident
# --profile-prior` on the shipped data (profile_prior_test.cpp).
find_package(yaml-cpp REQUIRED)
cmracd_add_test(tools_profile_prior_tests
  SOURCES profile_prior_test.cpp
  LIBS cmracd_ident_tool yaml-cpp)
target_compile_definitions(tools_profile_prior_tests PRIVATE CMRACD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tools.ident_demo.profile_prior_needs_ranges
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=2 "-DEXPECT_OUTPUT=--profile-prior needs --output-range and --input-range"
          "-DCOMMAND=${demo};--profile-prior;${data}" -P ${expect_exit})
add_test(NAME tools.ident_demo.profile_prior_malformed_file
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=2 "-DEXPECT_OUTPUT=malformed.csv:4: field 'u' \\(column 2\\) is not a finite number"
          "-DCOMMAND=${demo};--profile-prior;--output-range;0,5000;--input-range;0,10;${CMAKE_CURRENT_SOURCE_DIR}/malformed.csv"
          -P ${expect_exit})
add_test(NAME tools.ident_demo.profile_prior_bundled_file
  COMMAND ${CMAKE_COMMAND} -DEXPECT_CODE=0 "-DEXPECT_OUTPUT=      matrix: \\["
          "-DCOMMAND=${demo};--profile-prior;--output-range;0,5000;--input-range;0,10;--decimation;20;${data}"
          -P ${expect_exit})
