# Every program answers --version with "<name> <the project's VERSION>" on
# stdout and exit 0 (one ctest per program; check_version.cmake runs it).
foreach(_program cdr-server cdr-cli cdr-sim cdr-load cdr-plot cdr-bench cdr-geodetic)
  if(TARGET ${_program})
    add_test(NAME Version.${_program}
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${_program}>
              "-DEXPECTED=${_program} ${PROJECT_VERSION}" 
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_version.cmake)
    set_tests_properties(Version.${_program} PROPERTIES TIMEOUT 30)
  endif()
endforeach()
