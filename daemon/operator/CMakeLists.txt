# daemon/operator/: the control socket (varlink-style JSON over AF_UNIX) and
# its dispatcher. Talks to the loop only through LoopPort (loop_port.hpp).
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_library(cmracd_operator STATIC
  message_framing.cpp
  protocol.cpp
  status_json.cpp
  interface_description.cpp
  command_parameters.cpp
  control_ownership.cpp
  dispatcher.cpp
  control_server.cpp
)
target_include_directories(cmracd_operator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd_operator
  PUBLIC nlohmann_json::nlohmann_json Threads::Threads cmracd_supervisor_names
  PRIVATE cmracd_warnings)

# nlohmann::json at -O0 under ASan is slow enough to make the operator fuzz
# test (tests/daemon/operator/) exceed CI's budget; -O1 is what ASan's own
# documentation advises and keeps its reports exact.
if(CMRACD_SANITIZE)
  target_compile_options(cmracd_operator PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
