# One library with everything that computes. No ImGui, GLFW or GL here: the headless commands,
# the tests and the viewer all use this same code. Each folder is a concept (see README).
file(GLOB_RECURSE SHADELAB_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(shadelab_core STATIC ${SHADELAB_LIB_SOURCES})
target_include_directories(shadelab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(shadelab_core PUBLIC GLM_ENABLE_EXPERIMENTAL GLM_FORCE_CXX17)
# No fused multiply-adds anywhere (PUBLIC: the shader is a header, instantiated where it is used):
# the AVX-512 shader (raster/pixel_shader_lanes.inc) could fuse, and
# then its lanes would no longer give the SSE2 and AVX2 lanes' bits (raster/lanes.h).
target_compile_options(shadelab_core PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
# Functions and loops on cache-line and 32-byte boundaries (GCC's default is 16): the ray tracer's
# unchanged code ran bench-sphere 64 in 156 ms in one link and 178 ms in another, only because the
# functions around its BVH traversal had moved; aligned, 156-161 ms (docs/bench.md).
target_compile_options(shadelab_core PRIVATE $<$<CXX_COMPILER_ID:GNU>:-falign-functions=64 -falign-loops=32>)
target_link_libraries(shadelab_core
  PUBLIC glm::glm Threads::Threads
  PRIVATE shadelab_warnings OpenMeshCore OpenMeshTools nlohmann_json::nlohmann_json PkgConfig::STB)
