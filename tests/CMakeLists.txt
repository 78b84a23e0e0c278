# One Catch2 executable per area; each area's folder has its own CMakeLists.txt.
add_library(pushview_catch_main STATIC catch_main.cpp)
target_link_libraries(pushview_catch_main PUBLIC Catch2::Catch2)
foreach(area pipeline run eval io render sim learn)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
