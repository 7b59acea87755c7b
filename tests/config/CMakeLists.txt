cmracd_add_test(config_tests SOURCES yaml_section_test.cpp hal_section_test.cpp controller_section_test.cpp
  socketcan_section_test.cpp realtime_section_test.cpp strict_input_test.cpp
  LIBS cmracd_config cmracd_control cmracd_hal)
target_compile_definitions(config_tests PRIVATE CMRACD_PROFILES_DIR="${PROJECT_SOURCE_DIR}/config/profiles")
# The command line's strict input (daemon/command_line.*).
cmracd_add_test(command_line_tests SOURCES command_line_test.cpp LIBS cmracd_daemon_core)
