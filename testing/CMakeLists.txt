# testing/: what tests, benchmarks and tools share — the simulated water-brake
# plant of the seed (§3.2), the second-order closed-loop runner, the tuned
# water-brake configurations and the excitation signals. Header-only; nothing
# in the product (daemon/, hal/, config/, control/, ident/) may use it, and
# nothing outside tests/ includes from tests/.
add_library(cmracd_testing INTERFACE)
target_include_directories(cmracd_testing INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd_testing INTERFACE cmracd_control Eigen3::Eigen)
