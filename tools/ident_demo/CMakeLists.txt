# cmracd-ident: batch and online identification of a recorded run (CSV).
# cmracd-ident-generate: writes the synthetic water-brake run bundled as
# data/water_brake_prbs.csv (see generate_main.cpp for the command).

# The CSV reader on its own, so that tests/tools can link it.
add_library(cmracd_csv_series STATIC csv_series.cpp)
target_include_directories(cmracd_csv_series PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd_csv_series PRIVATE cmracd_warnings)

# The command line and the profile prior, also linked by tests/tools (the
# test that the shipped profiles' prior is what the tool prints).
add_library(cmracd_ident_tool STATIC demo_options.cpp profile_prior.cpp)
target_include_directories(cmracd_ident_tool PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd_ident_tool PUBLIC cmracd_csv_series cmracd_ident PRIVATE cmracd_warnings)

add_executable(cmracd-ident
  main.cpp
  model_printing.cpp
  online_estimates.cpp
)
target_link_libraries(cmracd-ident PRIVATE cmracd_ident_tool cmracd_csv_series cmracd_ident cmracd_warnings)

add_executable(cmracd-ident-generate generate_main.cpp)
target_include_directories(cmracd-ident-generate PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd-ident-generate PRIVATE cmracd_ident cmracd_testing cmracd_warnings)
