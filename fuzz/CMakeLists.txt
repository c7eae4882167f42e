# libFuzzer harnesses (issue 23): one executable per reader, <name>_fuzz. Configured by scripts/fuzz.sh
# (clang; the libraries with -fsanitize=fuzzer-no-link,address,undefined through CMAKE_CXX_FLAGS, the
# harnesses linked with -fsanitize=fuzzer). Torch-free layers only.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RVINAV_BUILD_FUZZ needs clang (libFuzzer): use scripts/fuzz.sh")
endif()

add_custom_target(rvinav_fuzz)

# rvinav_fuzz_target(name DEPS ... [SOURCES ...]): fuzz/<name>_fuzz.cpp linked against the layers it reads.
function(rvinav_fuzz_target name)
  cmake_parse_arguments(F "" "" "DEPS;SOURCES" ${ARGN})
  add_executable(${name}_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp ${F_SOURCES})
  target_include_directories(${name}_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name}_fuzz PRIVATE ${RVINAV_WARNINGS} -fsanitize=fuzzer)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzz PRIVATE ${F_DEPS})
  set_target_properties(${name}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(rvinav_fuzz ${name}_fuzz)
endfunction()

rvinav_fuzz_target(vln_episodes DEPS rvinav_task)
rvinav_fuzz_target(vln_episodes_gz DEPS rvinav_task)
rvinav_fuzz_target(ground_truth DEPS rvinav_task)
rvinav_fuzz_target(objectnav_episodes DEPS rvinav_task)
rvinav_fuzz_target(scene_json DEPS rvinav_scene)
rvinav_fuzz_target(glb DEPS rvinav_scene)
rvinav_fuzz_target(scan_glb DEPS rvinav_scene)
rvinav_fuzz_target(hm3d_semantic_txt DEPS rvinav_scene)
rvinav_fuzz_target(mp3d_house DEPS rvinav_scene)
rvinav_fuzz_target(semantic_ply DEPS rvinav_scene)
rvinav_fuzz_target(navmesh DEPS rvinav_nav)
rvinav_fuzz_target(habitat_navmesh DEPS rvinav_nav)
rvinav_fuzz_target(navgraph DEPS rvinav_nav)
rvinav_fuzz_target(external_labels DEPS rvinav_lang)
rvinav_fuzz_target(config DEPS rvinav_synth)
rvinav_fuzz_target(parse DEPS rvinav_lang)
# The one torch-free file of the train layer, compiled in directly (the layer itself needs LibTorch).
rvinav_fuzz_target(trajectory_record DEPS rvinav_lang SOURCES ${CMAKE_SOURCE_DIR}/src/train/trajectory_record.cpp)
