# The commands of README.md and the tutorial, run as written against this build (Debian's
# python3; the README's Python example needs python3-pandas and python3-protobuf).
add_test(NAME docs_commands
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands_test.py
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(docs_commands PROPERTIES LABELS multiprocess TIMEOUT 900)
