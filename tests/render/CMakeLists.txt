# The renderer's tests: camera math, PNG round trips, validation, label anchors, golden images
# and concurrency. They need no display and no GPU: OSMesa's llvmpipe renders on the CPU.
add_executable(rulelab_render_tests
  camera_test.cpp
  png_test.cpp
  renderer_test.cpp
  golden_test.cpp
  concurrency_test.cpp
)
target_include_directories(rulelab_render_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(rulelab_render_tests PRIVATE rulelab_render rulelab_desk Eigen3::Eigen GTest::gtest_main)
target_compile_definitions(rulelab_render_tests PRIVATE
  RULELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RULELAB_RENDER_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# OSMesa's own leaks are suppressed (tests/lsan.supp).
gtest_discover_tests(rulelab_render_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "${RULELAB_LSAN_ENVIRONMENT}")
