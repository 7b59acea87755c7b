# Google Benchmark programs. Run them from a Release or RelWithDebInfo build:
#   build/release/bench/identifier_bench
add_executable(identifier_bench identifier_bench.cpp)
target_include_directories(identifier_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(identifier_bench PRIVATE cmracd_ident benchmark::benchmark benchmark::benchmark_main cmracd_warnings)

add_executable(control_first_order_bench control_first_order_bench.cpp)
target_include_directories(control_first_order_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(control_first_order_bench PRIVATE cmracd_control benchmark::benchmark benchmark::benchmark_main cmracd_warnings)

add_executable(control_second_order_bench control_second_order_bench.cpp)
target_include_directories(control_second_order_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(control_second_order_bench PRIVATE cmracd_control cmracd_testing benchmark::benchmark benchmark::benchmark_main cmracd_warnings)

# One simulated hour of each sim profile through daemon::ProfileRun (wall time).
add_executable(simulated_hour_bench simulated_hour_bench.cpp)
target_include_directories(simulated_hour_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(simulated_hour_bench PRIVATE CMRACD_PROFILES_DIR="${PROJECT_SOURCE_DIR}/config/profiles")
target_link_libraries(simulated_hour_bench PRIVATE cmracd_daemon_core benchmark::benchmark benchmark::benchmark_main cmracd_warnings)

# The supervisor's stages per tick (docs/performance.md; goal <= 50 ns).
add_executable(supervisor_bench supervisor_bench.cpp)
target_include_directories(supervisor_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(supervisor_bench PRIVATE cmracd_supervisor benchmark::benchmark benchmark::benchmark_main cmracd_warnings)
