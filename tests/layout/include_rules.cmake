# The layering rules of the source tree, checked on every include line
# (cmake -P, run by ctest as layout.include_rules):
#   1. nothing outside tests/ includes from tests/ (shared support is testing/);
#   2. the product (daemon/ hal/ config/ control/ ident/) never includes testing/;
#   3. a control/<group>/detail/ header is internal to control/: only control/
#      and the tests may include it.
# Exits non-zero listing every offending file:line.
if(NOT DEFINED ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<source dir> -P include_rules.cmake")
endif()
file(GLOB_RECURSE sources RELATIVE ${ROOT}
  ${ROOT}/daemon/*.?pp ${ROOT}/hal/*.?pp ${ROOT}/config/*.?pp ${ROOT}/control/*.?pp ${ROOT}/ident/*.?pp
  ${ROOT}/testing/*.?pp ${ROOT}/bench/*.?pp ${ROOT}/tools/*.?pp)
set(violations "")
foreach(f IN LISTS sources)
  file(STRINGS ${ROOT}/${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  string(REGEX MATCH "^[a-z_]+" top ${f})
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[^\"]*\"([^\"]+)\".*$" "\\1" inc "${line}")
    if(inc MATCHES "^tests/")
      list(APPEND violations "${f}: includes ${inc} (rule 1: shared support belongs in testing/)")
    endif()
    if(inc MATCHES "^testing/" AND top MATCHES "^(daemon|hal|config|control|ident)$")
      list(APPEND violations "${f}: includes ${inc} (rule 2: the product does not use testing/)")
    endif()
    if(inc MATCHES "^control/[a-z_]+/detail/" AND NOT top STREQUAL "control")
      list(APPEND violations "${f}: includes ${inc} (rule 3: detail/ headers are internal to control/)")
    endif()
  endforeach()
endforeach()
list(LENGTH sources n)
if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "include rules broken:\n  ${text}")
endif()
message(STATUS "include rules hold in ${n} files")
