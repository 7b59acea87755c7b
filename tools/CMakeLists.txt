# Command-line tools around the libraries (the daemon itself lives in daemon/).
add_subdirectory(ident_demo)
add_subdirectory(config_docs)
add_subdirectory(cmracctl)
