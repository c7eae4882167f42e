# libFuzzer harnesses (issue 23): one executable per reader, <name>_fuzz. Configured by scripts/fuzz.sh
# (clang; the libraries with -fsanitize=fuzzer-no-link,address,undefined through CMAKE_CXX_FLAGS, the
# harnesses linked with -fsanitize=fuzzer). Torch-free layers, and (at the end) the LibTorch readers.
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
# `rvinav serve`'s request handling without the socket (serve/viewer_app.h). The serve layer links eval and
# so LibTorch, but the request handling does not need it: viewer_app.cpp and viewer_data.cpp read through the
# task layer and eval/training_plot.cpp (torch-free; it draws with eval/figure_canvas.cpp), and the page is the
# generated viewer_assets_data.cpp (written by the top-level CMakeLists.txt in every configuration). Those
# files are compiled in directly, so this harness links no LibTorch; http_server.cpp (cpp-httplib) is left out.
rvinav_fuzz_target(http_request DEPS rvinav_task SOURCES
  ${CMAKE_SOURCE_DIR}/src/serve/viewer_app.cpp ${CMAKE_SOURCE_DIR}/src/serve/viewer_data.cpp
  ${CMAKE_SOURCE_DIR}/src/eval/training_plot.cpp ${CMAKE_SOURCE_DIR}/src/eval/figure_canvas.cpp
  ${CMAKE_BINARY_DIR}/generated/viewer_assets_data.cpp)

# The readers of LibTorch's file formats: checkpoints (model/checkpoint.h) and encoder files
# (train/frozen_encoders.h). LibTorch is Debian's build and is not instrumented; rvinav's model layer and
# train/frozen_encoders.cpp (the only train file these readers need) are compiled here with the sanitizer
# flags like every other layer, into one library, so that the rest of the tree stays torch-free
# (RVINAV_WITH_TORCH=OFF) and the CLI and the other harnesses do not link LibTorch.
find_package(Torch REQUIRED)
find_library(RVINAV_BLAS_LIBRARY NAMES blas REQUIRED)
find_path(RVINAV_CBLAS_INCLUDE cblas.h PATH_SUFFIXES x86_64-linux-gnu REQUIRED)
file(GLOB fuzz_model_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/model/*.cpp)
add_library(rvinav_fuzz_torch STATIC ${fuzz_model_srcs} ${CMAKE_SOURCE_DIR}/src/train/frozen_encoders.cpp)
target_include_directories(rvinav_fuzz_torch PUBLIC ${CMAKE_SOURCE_DIR}/src PRIVATE ${RVINAV_CBLAS_INCLUDE})
target_compile_options(rvinav_fuzz_torch PRIVATE ${RVINAV_WARNINGS})
target_link_libraries(rvinav_fuzz_torch PUBLIC rvinav_render rvinav_lang ${TORCH_LIBRARIES} PRIVATE ${RVINAV_BLAS_LIBRARY})
target_precompile_headers(rvinav_fuzz_torch PRIVATE <torch/torch.h>)

rvinav_fuzz_target(checkpoint DEPS rvinav_fuzz_torch)
rvinav_fuzz_target(encoders DEPS rvinav_fuzz_torch)
# Writes those two harnesses' seeds with the product's own writers (a plain program, not a fuzz target).
add_executable(torch_seeds ${CMAKE_CURRENT_SOURCE_DIR}/torch_seeds.cpp)
target_include_directories(torch_seeds PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_options(torch_seeds PRIVATE ${RVINAV_WARNINGS})
target_link_libraries(torch_seeds PRIVATE rvinav_fuzz_torch)
set_target_properties(torch_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
add_dependencies(rvinav_fuzz torch_seeds)
