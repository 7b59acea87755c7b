# control/: reference models, MRAC / CMRAC of first and second order, robust
# modifications, PI baseline, output chain. Pure computation on ident/.
file(GLOB_RECURSE CMRACD_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cmracd_control STATIC ${CMRACD_CONTROL_SOURCES})
target_include_directories(cmracd_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd_control PUBLIC cmracd_ident Eigen3::Eigen PRIVATE cmracd_warnings)
