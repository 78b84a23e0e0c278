file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_render ${TEST_SOURCES})
target_link_libraries(test_render PRIVATE pushview_render pushview_catch_main)
catch_discover_tests(test_render TEST_PREFIX "render: " PROPERTIES ENVIRONMENT "DISPLAY=")
