file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_sim ${TEST_SOURCES})
target_link_libraries(test_sim PRIVATE pushview_sim pushview_catch_main)
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The committed benchmark scenes, for the regeneration test.
target_compile_definitions(test_sim PRIVATE PUSHVIEW_SCENES_DIR="${PROJECT_SOURCE_DIR}/benchmarks/scenes")
catch_discover_tests(test_sim TEST_PREFIX "sim: " PROPERTIES ENVIRONMENT "DISPLAY=")
