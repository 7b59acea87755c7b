# hal/: the driver interface, channel scaling, the null driver, and the
# simulated bench (sim/: plants, actuator and sensor models, faults), and the
# SocketCAN driver (socketcan/: a CAN I/O module over CAN_RAW).
file(GLOB CMRACD_HAL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/socketcan/*.cpp)
add_library(cmracd_hal STATIC ${CMRACD_HAL_SOURCES})
target_include_directories(cmracd_hal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmracd_hal PUBLIC Eigen3::Eigen PRIVATE cmracd_warnings)
