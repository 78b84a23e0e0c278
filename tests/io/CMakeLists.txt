file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The subcommands themselves are tested through CLI11 as main.cpp would run it.
add_executable(test_io ${TEST_SOURCES} ${PROJECT_SOURCE_DIR}/src/cli/cmd_validate.cpp
               ${PROJECT_SOURCE_DIR}/src/cli/cmd_render.cpp)
target_link_libraries(test_io PRIVATE pushview_eval pushview_catch_main CLI11::CLI11)
catch_discover_tests(test_io TEST_PREFIX "io: " PROPERTIES ENVIRONMENT "DISPLAY=")
