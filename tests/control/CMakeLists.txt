# One test program per area, so one area's failure to build does not hide
# another's results. Each globs its own folder.
foreach(area basics first_order second_order)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  if(sources)
    cmracd_add_test(control_${area}_tests SOURCES ${sources} LIBS cmracd_control cmracd_allocation_counter)
  endif()
endforeach()
add_subdirectory(robustness)
