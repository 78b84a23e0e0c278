# Tests of src/learn (Sec. IV-B U-Net completion).
find_package(Torch REQUIRED)
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_learn ${TEST_SOURCES})
target_link_libraries(test_learn PRIVATE pushview_learn ${TORCH_LIBRARIES} pushview_catch_main)
catch_discover_tests(test_learn TEST_PREFIX "learn: ")
target_compile_definitions(test_learn PRIVATE PUSHVIEW_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
