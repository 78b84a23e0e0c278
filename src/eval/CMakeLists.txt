# pushview_eval: scene and result I/O, config JSON, metrics, bench, reports, gates.
file(GLOB EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pushview_eval STATIC ${EVAL_SOURCES})
target_include_directories(pushview_eval PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pushview_eval PUBLIC pushview_pipeline pushview_render opencv_imgcodecs
                      nlohmann_json::nlohmann_json spdlog::spdlog TBB::tbb Threads::Threads)
target_compile_options(pushview_eval PRIVATE ${PUSHVIEW_WARNINGS})
target_compile_definitions(pushview_eval PRIVATE PUSHVIEW_VERSION="${PROJECT_VERSION}")
