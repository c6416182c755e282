# Checks of the documentation: every link and #anchor in the markdown files (and
# every docs/<name>.md#<anchor> cited in code) resolves, the flag table of
# docs/operations.md is what each program's --help says, and the complete request
# examples are valid requests. (The curl and Python snippets run as written in
# tests/server and tests/python.)
find_program(CDR_DOCS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CDR_DOCS_PYTHON)
  find_program(CDR_DOCS_PYTHON python3)
endif()
if(NOT CDR_DOCS_PYTHON)
  message(FATAL_ERROR "python3 not found: the Docs.* tests need it (scripts/bootstrap.sh installs it)")
endif()

add_test(NAME Docs.LinksResolve
  COMMAND ${CDR_DOCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.LinksResolve PROPERTIES TIMEOUT 60)

# Needs every program the table lists (a build without cdr-load or cdr-bench,
# such as the ASan stage's, leaves it to the normal build).
if(TARGET cdr-load AND TARGET cdr-bench)
  add_test(NAME Docs.FlagTableMatchesHelp
    COMMAND ${CDR_DOCS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/flag_table.py --check
            ${PROJECT_SOURCE_DIR}/docs/operations.md ${PROJECT_BINARY_DIR})
  set_tests_properties(Docs.FlagTableMatchesHelp PROPERTIES TIMEOUT 60)
endif()

add_test(NAME Docs.JsonExamplesAreValidRequests
  COMMAND ${CDR_DOCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_json_examples.py
          ${PROJECT_SOURCE_DIR} $<TARGET_FILE:cdr-cli>)
set_tests_properties(Docs.JsonExamplesAreValidRequests PROPERTIES TIMEOUT 60)
