# The closed-loop robustness suite of issue 10 ("Acceptance"): the shipped sim
# profiles, through the config loader, on plants that are not the design's;
# and the table of the robust default against a PI tuned on the nominal plant
# (docs/control.md, "Robustness against a tuned PI"):
#   build/<dir>/tests/control/robustness/cmracd-robustness-table
add_library(cmracd_robustness_cases STATIC
  robustness_cases.cpp
  closed_loop_run.cpp
  pi_tuning.cpp
  case_checks.cpp
)
target_include_directories(cmracd_robustness_cases PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(cmracd_robustness_cases PRIVATE CMRACD_PROFILES_DIR="${PROJECT_SOURCE_DIR}/config/profiles")
target_link_libraries(cmracd_robustness_cases PUBLIC cmracd_daemon_core PRIVATE cmracd_warnings)

cmracd_add_test(control_robustness_tests SOURCES robustness_test.cpp LIBS cmracd_robustness_cases)

add_executable(cmracd-robustness-table robustness_table.cpp)
target_link_libraries(cmracd-robustness-table PRIVATE cmracd_robustness_cases cmracd_warnings)
