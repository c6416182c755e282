# The flag dialect: old spellings rewritten (clients/flags, a unit test), and
# every program's --help against the dialect's rules with the old spellings
# still working (flag_dialect_test.py, on the built programs).
cdr_cc_test(NAME deprecated_flags_test
  SRCS deprecated_flags_test.cc env_fallback_test.cc
  DEPS cdr::flags cdr::testing
  LABELS tsan-safe)

find_program(CDR_FLAGS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TARGET cdr-load AND TARGET cdr-bench AND CDR_FLAGS_PYTHON)
  add_test(NAME FlagDialect.HelpFollowsTheDialectAndOldSpellingsWarn
    COMMAND ${CDR_FLAGS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/flag_dialect_test.py
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(FlagDialect.HelpFollowsTheDialectAndOldSpellingsWarn PROPERTIES TIMEOUT 120)
endif()
