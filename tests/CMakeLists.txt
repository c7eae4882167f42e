find_package(GTest REQUIRED)
include(GoogleTest)

# Tests find the real R2R / VLN-CE data through RVINAV_SHARED (default: the shared/ folder beside the checkout).
set(RVINAV_DEFAULT_SHARED "${CMAKE_SOURCE_DIR}/../shared")

# rvinav_tests(layer DEPS ...): tests/<layer>/*_test.cpp become one binary labelled `unit`,
# tests/<layer>/*_integration_test.cpp another labelled `integration`.
function(rvinav_tests layer)
  cmake_parse_arguments(T "" "" "DEPS;EXTRA" ${ARGN})
  file(GLOB all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  file(GLOB integ CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_integration_test.cpp)
  set(unit ${all})
  if(integ)
    list(REMOVE_ITEM unit ${integ})
  endif()
  foreach(kind unit integration)
    if(kind STREQUAL "unit")
      set(files ${unit})
    else()
      set(files ${integ})
    endif()
    if(NOT files)
      continue()
    endif()
    set(exe ${layer}_${kind}_tests)
    add_executable(${exe} ${files} ${CMAKE_CURRENT_SOURCE_DIR}/test_support.cpp ${T_EXTRA})
    target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${exe} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${exe} PRIVATE RVINAV_DEFAULT_SHARED="${RVINAV_DEFAULT_SHARED}"
                                              RVINAV_BINARY="$<TARGET_FILE:rvinav>")
    gtest_discover_tests(${exe} PROPERTIES LABELS ${kind} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

rvinav_tests(core DEPS rvinav_core)
rvinav_tests(scene DEPS rvinav_scene)
rvinav_tests(nav DEPS rvinav_nav Detour)  # Detour: the multi-tile navmesh test writes tiles with it
rvinav_tests(render DEPS rvinav_render)
rvinav_tests(sim DEPS rvinav_sim EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/test_scenes.cpp)
rvinav_tests(lang DEPS rvinav_lang)
rvinav_tests(task DEPS rvinav_task EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/test_scenes.cpp)
rvinav_tests(synth DEPS rvinav_synth)
if(RVINAV_WITH_TORCH)
  rvinav_tests(model DEPS rvinav_model)
  # The distributed test finds free ports and drives `rvinav launch` through the CLI's launcher.
  rvinav_tests(train DEPS rvinav_train EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/test_scenes.cpp ${CMAKE_SOURCE_DIR}/src/cli/launcher.cpp)
  rvinav_tests(eval DEPS rvinav_eval EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/test_scenes.cpp)
  rvinav_tests(serve DEPS rvinav_serve EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/serve/viewer_fixture.cpp)
endif()

# Every libFuzzer harness of `scripts/fuzz.sh --list` for a short fixed number of inputs (-seed=1) on its seeds,
# one test each, labelled `fuzz` (issue 23: a regression in a reader shows in the suite). scripts/setup.sh
# builds build-fuzz/ and the seeds; without them the tests fail, saying so.
execute_process(COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh --list OUTPUT_VARIABLE fuzz_targets
                RESULT_VARIABLE fuzz_list_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT fuzz_list_rc EQUAL 0)
  message(FATAL_ERROR "scripts/fuzz.sh --list failed (${fuzz_list_rc})")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh)
string(REPLACE "\n" ";" fuzz_targets "${fuzz_targets}")
foreach(t ${fuzz_targets})
  add_test(NAME Fuzz.${t} COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh --ci ${t})
  set_tests_properties(Fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
