cmracd_add_test(daemon_core_tests
  SOURCES spsc_ring_test.cpp run_summary_test.cpp tick_pipeline_test.cpp realtime_test.cpp
  LIBS cmracd_daemon_core cmracd_allocation_counter)
