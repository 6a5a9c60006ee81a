# The code that turns lesson files into figures (PNG and SVG). The lesson files sit beside it.
file(GLOB SHADELAB_LESSON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(shadelab_lessons STATIC ${SHADELAB_LESSON_SOURCES})
target_include_directories(shadelab_lessons PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(shadelab_lessons PUBLIC shadelab_core PRIVATE shadelab_warnings nlohmann_json::nlohmann_json)
target_compile_definitions(shadelab_lessons PUBLIC SHADELAB_LESSONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
