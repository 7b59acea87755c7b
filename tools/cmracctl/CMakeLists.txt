# cmracctl: the operator's client of cmracd's control socket
# (daemon/operator/, io.cmracd.Control over varlink-style NUL-framed JSON).
find_package(nlohmann_json 3 REQUIRED)
add_executable(cmracctl
  main.cpp
  varlink_client.cpp
  command_line.cpp
  human_output.cpp
)
target_include_directories(cmracctl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracctl PRIVATE nlohmann_json::nlohmann_json cmracd_warnings)
target_compile_definitions(cmracctl PRIVATE CMRACD_VERSION="${PROJECT_VERSION}")
