# daemon/: the loop, its clocks, telemetry and the cmracd executable.
find_package(Threads REQUIRED)
# The supervisor: state machine, detectors, reactions (docs/supervisor.md).
# Its own library below config/, which maps the profile's section onto it.
add_library(cmracd_supervisor STATIC
  supervisor/supervisor.cpp
  supervisor/names.cpp
  supervisor/fault_report.cpp
)
target_include_directories(cmracd_supervisor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd_supervisor PUBLIC cmracd_control cmracd_hal PRIVATE cmracd_warnings)

add_library(cmracd_daemon_core STATIC
  loop_clock.cpp
  csv_log_writer.cpp
  output_files.cpp
  run_summary.cpp
  tick_pipeline.cpp
  loop_runner.cpp
  command_line.cpp
  bench_factory.cpp
  profile_run.cpp
  realtime_setup.cpp
  stop_signals.cpp
)
target_include_directories(cmracd_daemon_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd_daemon_core PUBLIC cmracd_control cmracd_hal cmracd_config cmracd_supervisor Threads::Threads PRIVATE cmracd_warnings)

add_executable(cmracd main.cpp)
target_compile_definitions(cmracd PRIVATE CMRACD_VERSION="${PROJECT_VERSION}")
target_link_libraries(cmracd PRIVATE cmracd_daemon_core cmracd_warnings)
