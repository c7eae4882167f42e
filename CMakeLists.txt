cmake_minimum_required(VERSION 3.18)
project(rvinav LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# ccache keeps rebuilds of LibTorch translation units cheap on a 2-core machine.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # CCACHE_BASEDIR makes paths relative so that a second checkout (CI, a clean clone) hits the same cache;
  # CCACHE_NOHASHDIR keeps the build folder out of the hash of -g objects (build-fuzz/ compiles with -g),
  # which would otherwise miss in every clone — their debug info then names the first clone's folder.
  set(CMAKE_CXX_COMPILER_LAUNCHER env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${CCACHE_PROGRAM})
endif()

option(RVINAV_WITH_TORCH "Build the LibTorch layers (model, train, eval)" ON)
option(RVINAV_BUILD_TESTS "Build the GoogleTest suites" ON)
# libFuzzer harnesses under fuzz/ (clang only; scripts/fuzz.sh configures build-fuzz/ with the sanitizers).
option(RVINAV_BUILD_FUZZ "Build the libFuzzer harnesses (fuzz/)" OFF)

find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
pkg_check_modules(LINKGRAMMAR REQUIRED IMPORTED_TARGET link-grammar)
pkg_check_modules(LMDB REQUIRED IMPORTED_TARGET lmdb)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# stb_image decodes glTF base-colour images (PNG, JPEG) and stb_image_write encodes the exporter's (libstb-dev).
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# Episode videos (render/video_encoder.cpp only): H.264 through libavcodec's libx264, MP4 by libavformat.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
if(RVINAV_WITH_TORCH)
  find_package(Torch REQUIRED)
  # CBLAS (libblas-dev; at run time the libblas.so.3 alternative, OpenBLAS, the one LibTorch uses) for the
  # model's batched attention products.
  find_library(RVINAV_BLAS_LIBRARY NAMES blas REQUIRED)
  find_path(RVINAV_CBLAS_INCLUDE cblas.h PATH_SUFFIXES x86_64-linux-gnu REQUIRED)
endif()

set(RVINAV_WARNINGS -Wall -Wextra -Wno-unused-parameter)

# rvinav_layer(name DEPS ... PRIVATE_DEPS ...): one static library per DESIGN.md layer, includes rooted at
# src/. A layer with no sources yet is an INTERFACE library so that the tree configures while it grows.
function(rvinav_layer name)
  cmake_parse_arguments(L "" "" "DEPS;PRIVATE_DEPS;PCH" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp ${CMAKE_SOURCE_DIR}/src/${name}/detail/*.cpp)
  if(srcs)
    add_library(rvinav_${name} STATIC ${srcs})
    target_include_directories(rvinav_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
    target_compile_options(rvinav_${name} PRIVATE ${RVINAV_WARNINGS})
    target_link_libraries(rvinav_${name} PUBLIC ${L_DEPS} PRIVATE ${L_PRIVATE_DEPS})
    if(L_PCH)
      target_precompile_headers(rvinav_${name} PRIVATE ${L_PCH})
    endif()
  else()
    add_library(rvinav_${name} INTERFACE)
    target_include_directories(rvinav_${name} INTERFACE ${CMAKE_SOURCE_DIR}/src)
    target_link_libraries(rvinav_${name} INTERFACE ${L_DEPS} ${L_PRIVATE_DEPS})
  endif()
endfunction()

rvinav_layer(core DEPS nlohmann_json::nlohmann_json spdlog::spdlog ZLIB::ZLIB PNG::PNG Threads::Threads)
rvinav_layer(scene DEPS rvinav_core PRIVATE_DEPS TinyGLTF::TinyGLTF PkgConfig::STB)
rvinav_layer(nav DEPS rvinav_scene PRIVATE_DEPS Recast Detour)
rvinav_layer(render DEPS rvinav_scene PkgConfig::CAIRO PRIVATE_DEPS embree PkgConfig::LIBAV)
rvinav_layer(sim DEPS rvinav_nav rvinav_render)
rvinav_layer(lang DEPS rvinav_core PRIVATE_DEPS PkgConfig::LINKGRAMMAR)
rvinav_layer(task DEPS rvinav_sim rvinav_lang PkgConfig::CAIRO)
rvinav_layer(synth DEPS rvinav_task)

# The viewer's page (src/serve/assets/) embedded into a generated .cpp; editing one re-runs this configure step.
# Written whether or not LibTorch is built: the `http_request` fuzz harness (fuzz/CMakeLists.txt) compiles
# serve's request handling, which needs no LibTorch, into build-fuzz/ (RVINAV_WITH_TORCH=OFF).
file(GLOB viewer_assets CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/serve/assets/*)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${viewer_assets})
set(viewer_asset_entries "")
foreach(asset ${viewer_assets})
  get_filename_component(asset_name ${asset} NAME)
  file(READ ${asset} asset_text)
  string(FIND "${asset_text}" ")rvinav_asset\"" asset_clash)
  if(NOT asset_clash EQUAL -1)
    message(FATAL_ERROR "${asset} contains the raw-string delimiter )rvinav_asset\"")
  endif()
  string(APPEND viewer_asset_entries "      {\"${asset_name}\", R\"rvinav_asset(${asset_text})rvinav_asset\"},\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/generated/viewer_assets_data.cpp.in
     "// Generated by CMakeLists.txt from src/serve/assets/: do not edit.\n"
     "#include <map>\n#include \"serve/viewer_assets.h\"\n\nnamespace rvinav {\n\n"
     "const std::string& viewer_asset(const std::string& name) {\n"
     "  static const std::map<std::string, std::string> assets = {\n@viewer_asset_entries@  };\n"
     "  static const std::string none;\n  auto it = assets.find(name);\n"
     "  return it == assets.end() ? none : it->second;\n}\n\n}  // namespace rvinav\n")
configure_file(${CMAKE_BINARY_DIR}/generated/viewer_assets_data.cpp.in ${CMAKE_BINARY_DIR}/generated/viewer_assets_data.cpp @ONLY)

set(RVINAV_CLI_LIBS rvinav_synth)
if(RVINAV_WITH_TORCH)
  # Torch headers are precompiled per layer: LibTorch translation units are slow to compile on 2 cores.
  rvinav_layer(model DEPS rvinav_lang ${TORCH_LIBRARIES} PRIVATE_DEPS ${RVINAV_BLAS_LIBRARY} PCH <torch/torch.h>)
  target_include_directories(rvinav_model PRIVATE ${RVINAV_CBLAS_INCLUDE})
  rvinav_layer(train DEPS rvinav_model rvinav_task PkgConfig::LMDB PRIVATE_DEPS gloo PCH <torch/torch.h>)
  # Data-parallel training through c10d: Gloo always (Debian's libtorch ships ProcessGroupGloo; libgloo-dev
  # has its headers); NCCL only when this LibTorch was built with CUDA and NCCL's header is installed.
  # USE_C10D_GLOO / USE_C10D_NCCL are defined in communicator.cpp itself, after the precompiled torch
  # header, so the layer's PCH (and every other translation unit's ccache entry) stays the same.
  if(TORCH_CUDA_LIBRARIES)
    find_path(NCCL_INCLUDE_DIR nccl.h)
    if(NCCL_INCLUDE_DIR)
      set_source_files_properties(${CMAKE_SOURCE_DIR}/src/train/communicator.cpp PROPERTIES COMPILE_DEFINITIONS RVINAV_WITH_NCCL)
      message(STATUS "rvinav: NCCL backend enabled (${NCCL_INCLUDE_DIR})")
    endif()
  endif()
  rvinav_layer(eval DEPS rvinav_train PCH <torch/torch.h>)
  # `rvinav serve` (DESIGN §1: serve above eval): cpp-httplib (Debian builds it as a library, with the
  # TLS and compression options its pkg-config file names) only in serve/http_server.cpp; the page's
  # files are the generated .cpp above.
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  rvinav_layer(serve DEPS rvinav_eval PRIVATE_DEPS PkgConfig::HTTPLIB)
  target_sources(rvinav_serve PRIVATE ${CMAKE_BINARY_DIR}/generated/viewer_assets_data.cpp)
  list(APPEND RVINAV_CLI_LIBS rvinav_eval rvinav_serve)
endif()

# The CLI: every src/cli/*.cpp registers its own subcommand through a static registrar, so the files are
# compiled straight into the executable (a static library would let the linker drop them).
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
if(NOT RVINAV_WITH_TORCH)
  list(FILTER cli_srcs EXCLUDE REGEX ".*/torch_.*\\.cpp$")
endif()
add_executable(rvinav ${cli_srcs})
# Where the shipped models/ live (cli_support.cpp: models_dir); one file, so no other unit's ccache entry changes.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/cli/cli_support.cpp PROPERTIES
  COMPILE_DEFINITIONS RVINAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(rvinav PRIVATE ${RVINAV_WARNINGS})
target_link_libraries(rvinav PRIVATE ${RVINAV_CLI_LIBS} CLI11::CLI11)
set_target_properties(rvinav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(RVINAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(RVINAV_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
