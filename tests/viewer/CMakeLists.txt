# The viewer as a real window under Xvfb (Mesa llvmpipe): ctest label `viewer`. Each test runs
# the shadelab binary with a script and checks its screenshot and state dump against the
# headless commands (viewer_check.cpp). Without xvfb-run the tests skip with a message.
if(NOT SHADELAB_VIEWER)
  return()
endif()

add_executable(shadelab_viewer_check viewer_check.cpp)
target_link_libraries(shadelab_viewer_check PRIVATE shadelab_core nlohmann_json::nlohmann_json shadelab_warnings)

file(GLOB SHADELAB_VIEWER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.sh)
foreach(script ${SHADELAB_VIEWER_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME viewer.${name}
           COMMAND bash ${script} $<TARGET_FILE:shadelab> $<TARGET_FILE:shadelab_viewer_check>
                   ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(viewer.${name} PROPERTIES LABELS viewer TIMEOUT 180 SKIP_RETURN_CODE 77)
endforeach()

# The viewer's logic without a window (replay cursor, equation text, script parser).
find_package(GTest CONFIG REQUIRED)
add_executable(shadelab_viewer_tests replay_test.cpp llvmpipe_test.cpp)
target_link_libraries(shadelab_viewer_tests PRIVATE shadelab_app shadelab_llvmpipe GTest::gtest_main shadelab_warnings)
gtest_discover_tests(shadelab_viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer)
