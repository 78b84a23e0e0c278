file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_run ${TEST_SOURCES})
target_include_directories(test_run PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(test_run PRIVATE pushview_eval pushview_catch_main)
catch_discover_tests(test_run TEST_PREFIX "run: ")
# The CLI end to end: every bad input gives one line naming the file, exit 2, no result.
add_test(NAME "cli: pushview run bad inputs" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_run_bad_input.sh $<TARGET_FILE:pushview>)
add_test(NAME "cli: pushview run on a raw frame and a scene" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_run_ok.sh $<TARGET_FILE:pushview>)
