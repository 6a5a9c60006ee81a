# libFuzzer targets (issue 8). Built only with -DSHADELAB_FUZZ=ON and clang++; scripts/fuzz.sh
# configures a separate build dir (build-fuzz) with clang and ASan+UBSan for every target:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DSHADELAB_FUZZ=ON \
#     -DSHADELAB_SANITIZE=address,undefined -DSHADELAB_VIEWER=OFF -DSHADELAB_BENCHMARKS=OFF
# The libraries under test get coverage instrumentation (-fsanitize=fuzzer-no-link) so libFuzzer
# sees their branches; only the fuzz executables link libFuzzer itself (-fsanitize=fuzzer).
# Each target is fuzz_<name>, its seed corpus tests/fuzz/corpus/<name>/, its dictionary
# tests/fuzz/<dict>.dict. `ctest -L fuzz` replays every seed once (fast regression check).
if(NOT SHADELAB_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "SHADELAB_FUZZ needs clang++ (libFuzzer); fuzz targets skipped with ${CMAKE_CXX_COMPILER_ID}")
  return()
endif()

foreach(lib shadelab_core shadelab_lessons)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

# The seed directories of a target: its own corpus (valid files and past crashers) and the
# bad-input corpus of tests/bad_input (scripts/fuzz.sh uses the same mapping).
function(shadelab_fuzz_seeds name out)
  set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(bad ${PROJECT_SOURCE_DIR}/tests/bad_input)
  if(name STREQUAL "scene_json")
    list(APPEND dirs ${bad}/scene ${bad}/scene_ok)
  elseif(name STREQUAL "lesson_json")
    list(APPEND dirs ${bad}/lesson)
  elseif(name MATCHES "^mesh_(.*)$")
    list(APPEND dirs ${bad}/mesh/${CMAKE_MATCH_1} ${bad}/mesh_ok/${CMAKE_MATCH_1})
  endif()
  set(${out} ${dirs} PARENT_SCOPE)
endfunction()

# name | source | libraries
function(shadelab_fuzz_target name source)
  add_executable(fuzz_${name} ${source})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE shadelab_core shadelab_warnings ${ARGN})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  # Regression: every seed (valid files, bad inputs, past crashers) replayed once.
  shadelab_fuzz_seeds(${name} seeds)
  add_test(NAME fuzz.${name}.seeds COMMAND fuzz_${name} -runs=0 -rss_limit_mb=2048 -timeout=10 ${seeds})
  set_tests_properties(fuzz.${name}.seeds PROPERTIES LABELS fuzz TIMEOUT 300)
  set_property(GLOBAL APPEND PROPERTY SHADELAB_FUZZ_TARGETS fuzz_${name})
endfunction()

shadelab_fuzz_target(scene_json fuzz_scene_json.cpp)
target_compile_definitions(fuzz_scene_json PRIVATE SHADELAB_FUZZ_SCENE_DIR="${PROJECT_SOURCE_DIR}/tests/bad_input/scene")
foreach(fmt obj off ply stl)
  string(TOUPPER ${fmt} FMT)
  shadelab_fuzz_target(mesh_${fmt} fuzz_mesh.cpp)
  target_compile_definitions(fuzz_mesh_${fmt} PRIVATE SHADELAB_FUZZ_FORMAT=${FMT})
endforeach()
if(EXISTS ${PROJECT_SOURCE_DIR}/lessons/src/lesson.h)
  shadelab_fuzz_target(lesson_json fuzz_lesson_json.cpp shadelab_lessons)
  target_compile_definitions(fuzz_lesson_json PRIVATE SHADELAB_FUZZ_LESSON_DIR="${PROJECT_SOURCE_DIR}/tests/bad_input/lesson")
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/lib/trace/trace_json.h AND EXISTS ${PROJECT_SOURCE_DIR}/lib/trace/trace_json.cpp)
  shadelab_fuzz_target(trace_json fuzz_trace_json.cpp)
endif()

get_property(targets GLOBAL PROPERTY SHADELAB_FUZZ_TARGETS)
add_custom_target(fuzz_all DEPENDS ${targets})
