# The `shadelab` command: command-line parsing, the headless subcommands and the viewer.
file(GLOB SHADELAB_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_library(shadelab_commands STATIC ${SHADELAB_COMMAND_SOURCES})
target_include_directories(shadelab_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_commands
  PUBLIC shadelab_core shadelab_lessons
  PRIVATE shadelab_warnings nlohmann_json::nlohmann_json)

if(SHADELAB_VIEWER)
  find_package(glfw3 3.3 CONFIG REQUIRED)
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  add_library(imgui_glfw_gl3 INTERFACE)
  target_link_libraries(imgui_glfw_gl3 INTERFACE PkgConfig::IMGUI glfw OpenGL::GL ${CMAKE_DL_LIBS})
  target_include_directories(imgui_glfw_gl3 INTERFACE ${IMGUI_INCLUDEDIR}/backends)
  file(GLOB SHADELAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
  add_library(shadelab_app STATIC ${SHADELAB_APP_SOURCES})
  target_include_directories(shadelab_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(shadelab_app PUBLIC shadelab_core shadelab_lessons imgui_glfw_gl3
                        PRIVATE shadelab_warnings nlohmann_json::nlohmann_json)
  target_compile_definitions(shadelab_app PUBLIC SHADELAB_HAVE_VIEWER=1)
  target_compile_definitions(shadelab_commands PRIVATE SHADELAB_HAVE_VIEWER=1)  # cmd_view.cpp calls the app

  # Mesa's llvmpipe through EGL's surfaceless platform, for `shadelab bench --llvmpipe`.
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  file(GLOB SHADELAB_LLVMPIPE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/llvmpipe/*.cpp)
  add_library(shadelab_llvmpipe STATIC ${SHADELAB_LLVMPIPE_SOURCES})
  target_include_directories(shadelab_llvmpipe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(shadelab_llvmpipe PUBLIC shadelab_core PRIVATE OpenGL::OpenGL OpenGL::EGL shadelab_warnings)
  target_link_libraries(shadelab_commands PRIVATE shadelab_llvmpipe)
  target_compile_definitions(shadelab_commands PRIVATE SHADELAB_HAVE_LLVMPIPE=1)
endif()

add_executable(shadelab main.cpp)
target_link_libraries(shadelab PRIVATE shadelab_commands CLI11::CLI11 shadelab_warnings)
if(SHADELAB_VIEWER)
  target_link_libraries(shadelab PRIVATE shadelab_app)
endif()
