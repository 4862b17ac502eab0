# The layers (docs/architecture.md): every #include of the sources against the table of what
# each folder may use, and the check's own proof that it catches violations. (The link-time half
# is the <target>_layer_check libraries of cmake/layers.cmake, built with the tests.)
add_test(NAME layers.includes
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/include_check.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME layers.include_check_self_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/include_check.py --self-test)
set_tests_properties(layers.includes layers.include_check_self_test PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 60)
