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
