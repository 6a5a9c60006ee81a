find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Unit tests: tests/*_test.cpp, one binary (pbrt style), tests named TEST(Concept, What).
file(GLOB SHADELAB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(shadelab_tests ${SHADELAB_TEST_SOURCES})
target_link_libraries(shadelab_tests PRIVATE shadelab_core shadelab_lessons GTest::gtest_main GTest::gmock
                      shadelab_warnings nlohmann_json::nlohmann_json)
target_compile_definitions(shadelab_tests PRIVATE
  SHADELAB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SHADELAB_BINARY="$<TARGET_FILE:shadelab>"
  SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(shadelab_tests shadelab)
gtest_discover_tests(shadelab_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Numerical stress tests: tests/stress/*_test.cpp, ctest label `stress`.
file(GLOB SHADELAB_STRESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stress/*_test.cpp)
if(SHADELAB_STRESS_SOURCES)
  add_executable(shadelab_stress_tests ${SHADELAB_STRESS_SOURCES})
  target_link_libraries(shadelab_stress_tests PRIVATE shadelab_core GTest::gtest_main shadelab_warnings)
  gtest_discover_tests(shadelab_stress_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stress)
endif()

# Command-line tests: the real binary as a process (tests/cli/*.sh), label `cli`.
file(GLOB SHADELAB_CLI_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${SHADELAB_CLI_SCRIPTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:shadelab> ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()

# Further test folders add themselves (viewer under Xvfb, benchmarks, fuzzing).
foreach(dir viewer bench fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
