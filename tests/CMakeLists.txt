include(GoogleTest)
add_library(cdr_testing INTERFACE)
target_include_directories(cdr_testing INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(cdr_testing INTERFACE GTest::gmock absl::status absl::statusor)
add_library(cdr::testing ALIAS cdr_testing)

# Each subfolder mirrors core/ or api/ and adds its own cdr_cc_test targets.
file(GLOB _cdr_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_cdr_test_dirs})
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
