cmake_minimum_required(VERSION 3.16)
project(tetspray VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TETSPRAY_WERROR "Treat warnings as errors (the test build turns this on)" OFF)
option(TETSPRAY_TESTS "Build the GoogleTest suites" ON)
set(TETSPRAY_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

add_compile_options(-Wall -Wextra)
if(TETSPRAY_WERROR)
  add_compile_options(-Werror)
endif()
if(TETSPRAY_SANITIZE)
  add_compile_options(-fsanitize=${TETSPRAY_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TETSPRAY_SANITIZE})
endif()

# decoder/: the dependency-free core (standard library only); it also compiles to WebAssembly.
file(GLOB TETSPRAY_DECODER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/decoder/*.cpp)
add_library(tetspray_decoder STATIC ${TETSPRAY_DECODER_SOURCES})
target_include_directories(tetspray_decoder PUBLIC ${PROJECT_SOURCE_DIR})

if(EMSCRIPTEN)
  # The WebAssembly decoder (emcmake cmake): decoder/ only, the flat C API exported, no
  # exceptions, no filesystem; an ES module factory that the npm package wraps (web/lib/). The
  # glue is built for web and worker only: in Node, web/lib/index.node.js hands it the .wasm
  # bytes, and the glue's own Node code (require, __dirname, process handlers) is not wanted.
  #
  # Size against speed: a page downloads the .wasm before it shows anything (bench/run-wasm prints
  # its size and its speed against native). -O3 everywhere inlined the whole chunk decoder into
  # one 50 KB function, most of it code that runs once per stream. So only the inner loop -- the
  # splits, the walks, the LOD chunks, the level checks and the boundary -- is compiled for speed
  # (-O2: as fast here as -O3, and smaller), the rest (the C API, the header, the payload layouts
  # and the base, the paper mode, per-tet data) for size, and the allocator is emmalloc, smaller
  # than dlmalloc. -Oz goes on those files only: emcc puts -fno-inline-functions on a command line
  # that has -Oz anywhere, before the file's own options, so -Oz alone would also stop the inlining
  # of libc++'s one-line wrappers (more code, not less); the -finline-functions after it undoes
  # that. The inner loop's files come first in the link: where a hot and a cold file compile the
  # same inline function or template (a coder's bit, a vector's growth), the linker keeps the
  # first copy, and the inner loop is to run its own, compiled for speed. Loop unrolling stays only
  # in the walks (model_walk.cpp): in the LOD chunk's loop, the level checks and the boundary it
  # made the module 660 bytes larger gzipped for no speed bench/run-wasm could tell; in the splits
  # (refine.cpp) 530 bytes, for 3 - 4 % of the WebAssembly decoder's speed (73 - 76 % of native
  # against 77 - 79 %, back-to-back runs of 22 December 2026), which stream version 5's boundary
  # fan and compact header needed to stay under 40 KB (39,659 bytes; 40,190 with it).
  set(TETSPRAY_WASM_HOT_SOURCES "")
  foreach(hot refine.cpp model_walk.cpp decode_v2.cpp level_check.cpp mesh.cpp)
    list(APPEND TETSPRAY_WASM_HOT_SOURCES ${PROJECT_SOURCE_DIR}/decoder/${hot})
  endforeach()
  set(TETSPRAY_WASM_COLD_SOURCES ${TETSPRAY_DECODER_SOURCES})
  list(REMOVE_ITEM TETSPRAY_WASM_COLD_SOURCES ${TETSPRAY_WASM_HOT_SOURCES})
  add_executable(tetspray_wasm ${TETSPRAY_WASM_HOT_SOURCES} ${TETSPRAY_WASM_COLD_SOURCES})
  target_include_directories(tetspray_wasm PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(tetspray_wasm PRIVATE -fno-exceptions -O2)
  target_compile_definitions(tetspray_wasm PRIVATE TETSPRAY_NO_COST_METER)
  set_source_files_properties(${TETSPRAY_WASM_COLD_SOURCES} PROPERTIES
                              COMPILE_OPTIONS "-Oz;-finline-functions")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/decoder/decode_v2.cpp
                              ${PROJECT_SOURCE_DIR}/decoder/refine.cpp
                              ${PROJECT_SOURCE_DIR}/decoder/level_check.cpp
                              ${PROJECT_SOURCE_DIR}/decoder/mesh.cpp
                              PROPERTIES COMPILE_OPTIONS "-fno-unroll-loops")
  set(TETSPRAY_WASM_EXPORTS
      _malloc _free _tetspray_decoder_create _tetspray_decoder_destroy _tetspray_decoder_append
      _tetspray_decoder_status _tetspray_decoder_error _tetspray_decoder_error_message
      _tetspray_decoder_total_lods _tetspray_decoder_final_vertex_count
      _tetspray_decoder_final_tet_count _tetspray_decoder_stream_bytes _tetspray_decoder_bounds
      _tetspray_decoder_lod_count _tetspray_decoder_vertex_count _tetspray_decoder_tet_count
      _tetspray_decoder_positions_f32 _tetspray_decoder_positions_f64 _tetspray_decoder_tets
      _tetspray_decoder_boundary_triangles _tetspray_decoder_boundary_tets
      _tetspray_decoder_field_count _tetspray_decoder_field_name _tetspray_decoder_field_components
      _tetspray_decoder_field_values _tetspray_decoder_permutation
      _tetspray_decoder_region_set_count _tetspray_decoder_region_set_name
      _tetspray_decoder_region_labels _tetspray_decoder_cell_field_count
      _tetspray_decoder_cell_field_name _tetspray_decoder_cell_field_components
      _tetspray_decoder_cell_field_values)
  string(REPLACE ";" "," TETSPRAY_WASM_EXPORTS_CSV "${TETSPRAY_WASM_EXPORTS}")
  target_link_options(tetspray_wasm PRIVATE
    -O3 -fno-exceptions -sMALLOC=emmalloc
    -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createTetsprayModule
    -sENVIRONMENT=web,worker -sFILESYSTEM=0
    -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB
    -sEXPORTED_FUNCTIONS=[${TETSPRAY_WASM_EXPORTS_CSV}]
    -sEXPORTED_RUNTIME_METHODS=[HEAPU8,HEAPU32,HEAPF32,HEAPF64,UTF8ToString]
    -sINCOMING_MODULE_JS_API=[wasmBinary,locateFile,instantiateWasm,print,printErr])
  set_target_properties(tetspray_wasm PROPERTIES OUTPUT_NAME tetspray_decoder SUFFIX ".mjs")
  return()
endif()

# A decoder-only build: decoder/ and tests/tools/lod_hashes, nothing that needs the encoder's
# libraries. scripts/test builds it with -m32, so that the decoder's length and offset arithmetic is
# tested with a 32-bit size_t natively, as in WebAssembly (tests/test_hostile_streams.cpp).
option(TETSPRAY_DECODER_ONLY "Build only the decoder and lod_hashes" OFF)
if(TETSPRAY_DECODER_ONLY)
  add_executable(lod_hashes ${PROJECT_SOURCE_DIR}/tests/tools/lod_hashes.cpp)
  target_link_libraries(lod_hashes PRIVATE tetspray_decoder)
  return()
endif()

# encoder/: native only. Mesh readers and writers, simplification and encoding.
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)  # the encoder writes both walk orders at once
find_path(GLM_INCLUDE_DIR glm/glm.hpp REQUIRED)
file(GLOB TETSPRAY_ENCODER_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/encoder/*.cpp ${PROJECT_SOURCE_DIR}/encoder/io/*.cpp
     ${PROJECT_SOURCE_DIR}/encoder/stages/*.cpp ${PROJECT_SOURCE_DIR}/encoder/quality/*.cpp)
add_library(tetspray_encoder STATIC ${TETSPRAY_ENCODER_SOURCES})
target_include_directories(tetspray_encoder PUBLIC ${PROJECT_SOURCE_DIR} ${GLM_INCLUDE_DIR})
target_link_libraries(tetspray_encoder PUBLIC tetspray_decoder ZLIB::ZLIB Threads::Threads)

# The command-line tool.
file(GLOB TETSPRAY_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/encoder/cli/*.cpp)
add_executable(tetspray ${TETSPRAY_CLI_SOURCES})
target_link_libraries(tetspray PRIVATE tetspray_encoder)

if(TETSPRAY_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One test executable per tests/test_*.cpp, so a suite builds and fails on its own.
  add_library(tetspray_test_util STATIC ${PROJECT_SOURCE_DIR}/tests/test_util.cpp
              ${PROJECT_SOURCE_DIR}/tests/tools/hostile_streams.cpp)
  target_link_libraries(tetspray_test_util PUBLIC tetspray_encoder GTest::gtest)
  target_compile_definitions(tetspray_test_util PUBLIC
    TETSPRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TETSPRAY_CLI="$<TARGET_FILE:tetspray>"
    TETSPRAY_LOD_HASHES="$<TARGET_FILE:lod_hashes>")
  file(GLOB TETSPRAY_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/test_*.cpp)
  list(REMOVE_ITEM TETSPRAY_TEST_SOURCES ${PROJECT_SOURCE_DIR}/tests/test_util.cpp)
  foreach(src ${TETSPRAY_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE tetspray_test_util GTest::gtest_main)
    add_dependencies(${name} tetspray lod_hashes)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()
endif()

option(TETSPRAY_BENCH "Build the codec benchmark (bench/run runs it)" ON)
if(TETSPRAY_BENCH)
  # bench/decode_time: the decoding speed of one stream; bench/build-v1 builds the same file
  # against the version-1 decoder, so that both versions are timed by the same code.
  add_executable(decode_time ${PROJECT_SOURCE_DIR}/bench/decode_time.cpp)
  target_link_libraries(decode_time PRIVATE tetspray_decoder)
  add_executable(bench_codec ${PROJECT_SOURCE_DIR}/bench/bench_codec.cpp)
  target_link_libraries(bench_codec PRIVATE tetspray_encoder)
  target_compile_definitions(bench_codec PRIVATE
    TETSPRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TETSPRAY_DECODE_TIME="$<TARGET_FILE:decode_time>")
  add_dependencies(bench_codec decode_time)
  # The rate-distortion benchmark on the shared meshes (bench/run runs it; not in scripts/test).
  add_executable(bench_quality ${PROJECT_SOURCE_DIR}/bench/bench_quality.cpp)
  target_link_libraries(bench_quality PRIVATE tetspray_encoder)
  target_compile_definitions(bench_quality PRIVATE TETSPRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# tests/tools/lod_hashes: the native reference of the WebAssembly decoder's tests (tests/js) and
# benchmark (bench/run-wasm): per-level hashes of the decoded arrays, and decode timing.
if(TETSPRAY_TESTS OR TETSPRAY_BENCH)
  add_executable(lod_hashes ${PROJECT_SOURCE_DIR}/tests/tools/lod_hashes.cpp)
  target_link_libraries(lod_hashes PRIVATE tetspray_decoder)
  # tests/tools/make_hostile: writes the hand-made hostile streams (tests/hostile/).
  add_executable(make_hostile ${PROJECT_SOURCE_DIR}/tests/tools/make_hostile.cpp
                 ${PROJECT_SOURCE_DIR}/tests/tools/hostile_streams.cpp)
  target_link_libraries(make_hostile PRIVATE tetspray_encoder)
endif()
