# The operator interface (issue 12): framing, the dispatcher against a fake
# loop (ownership, replies, timeouts, Watch, credentials, introspection), the
# real socket server, and a seeded fuzz test of framing + dispatcher.
cmracd_add_test(daemon_operator_tests
  SOURCES message_framing_test.cpp dispatcher_test.cpp status_json_test.cpp
  LIBS cmracd_operator)

cmracd_add_test(daemon_operator_server_tests
  SOURCES control_server_test.cpp
  LIBS cmracd_operator)

cmracd_add_test(daemon_operator_fuzz_tests
  SOURCES operator_fuzz_test.cpp
  LIBS cmracd_operator)

# cmracctl against an in-process server: output, exit codes, the shell.
cmracd_add_test(daemon_operator_cmracctl_tests
  SOURCES cmracctl_test.cpp
  LIBS cmracd_operator)
target_compile_definitions(daemon_operator_cmracctl_tests PRIVATE CMRACCTL_PATH="$<TARGET_FILE:cmracctl>")
add_dependencies(daemon_operator_cmracctl_tests cmracctl)
if(CMRACD_SANITIZE)
  # See daemon/operator/CMakeLists.txt: the fuzz test's JSON work at -O1.
  target_compile_options(daemon_operator_fuzz_tests PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
