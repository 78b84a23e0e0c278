file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_pipeline ${TEST_SOURCES})
target_link_libraries(test_pipeline PRIVATE pushview_pipeline pushview_catch_main)
catch_discover_tests(test_pipeline TEST_PREFIX "pipeline: ")
