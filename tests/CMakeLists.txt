find_package(GTest REQUIRED)
add_executable(obscura_tests
  raster_coverage_test.cpp)
target_link_libraries(obscura_tests PRIVATE obscura_engine obscura_scenes GTest::gtest_main)
obscura_warnings(obscura_tests)
include(GoogleTest)
gtest_discover_tests(obscura_tests DISCOVERY_TIMEOUT 60)
