# pushview_dataset: scenes, results, cameras and configs on disk (docs/format.md). OpenCV + JSON, no VTK.
# libpng directly: image_read.cpp decodes PNGs with its own error handler (no stderr lines).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)  # likewise libjpeg for JPEG (jpeg_decode.cpp)
file(GLOB DATASET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pushview_dataset STATIC ${DATASET_SOURCES})
target_link_libraries(pushview_dataset PUBLIC pushview_pipeline opencv_imgcodecs nlohmann_json::nlohmann_json
                      PRIVATE PNG::PNG JPEG::JPEG)
target_compile_options(pushview_dataset PRIVATE ${PUSHVIEW_WARNINGS})
