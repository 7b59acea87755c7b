cmracd_add_test(daemon_core_tests
  SOURCES spsc_ring_test.cpp run_summary_test.cpp tick_pipeline_test.cpp realtime_test.cpp
  LIBS cmracd_daemon_core cmracd_allocation_counter)

# The supervisor: detectors on hand-worked sequences, the state machine on a scripted driver.
cmracd_add_test(daemon_supervisor_tests
  SOURCES supervisor_detectors_test.cpp supervisor_test.cpp
  LIBS cmracd_supervisor cmracd_allocation_counter)

# Log and summary I/O (issue 9): /dev/full, a file-size limit, closed and stalled pipes, the
# output files opened before the run, the summary written whole or not at all.
cmracd_add_test(daemon_output_tests
  SOURCES csv_log_failure_test.cpp output_files_test.cpp
  LIBS cmracd_daemon_core)

# The operator interface (issue 12): framing, dispatcher, the socket server, a fuzz test.
add_subdirectory(operator)

# Saved and restored adaptation (issue 12, item 6): the laws' adapted vectors, the slot's warm
# start, the atomic file and its rejections.
cmracd_add_test(daemon_adaptation_tests SOURCES adaptation_test.cpp LIBS cmracd_daemon_core cmracd_allocation_counter)

# The operator's commands at the tick boundary (issue 12).
cmracd_add_test(daemon_tick_operator_tests
  SOURCES tick_operator_test.cpp
  LIBS cmracd_daemon_core cmracd_allocation_counter)
target_compile_definitions(daemon_tick_operator_tests PRIVATE CMRACD_PROFILES="${PROJECT_SOURCE_DIR}/config/profiles")

# ... and with the whole service running around the tick on other threads.
cmracd_add_test(daemon_service_allocation_tests
  SOURCES service_allocation_test.cpp
  LIBS cmracd_daemon_core cmracd_allocation_counter)
target_compile_definitions(daemon_service_allocation_tests PRIVATE CMRACD_PROFILES="${PROJECT_SOURCE_DIR}/config/profiles")
