file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_io ${TEST_SOURCES})
target_link_libraries(test_io PRIVATE pushview_eval pushview_catch_main)
catch_discover_tests(test_io TEST_PREFIX "io: ")
