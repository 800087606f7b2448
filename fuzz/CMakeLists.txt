# The libFuzzer targets (scripts/fuzz builds them into build/fuzz). A project of its own, so the
# main build stays as it is for g++; this one needs clang (CC=clang-14 CXX=clang++-14) and builds
# the decoder and encoder sources again with coverage instrumentation and the sanitizers.
cmake_minimum_required(VERSION 3.16)
project(tetspray_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (CXX=clang++-14): libFuzzer is clang's")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

get_filename_component(TETSPRAY_ROOT ${PROJECT_SOURCE_DIR}/.. ABSOLUTE)
set(SANITIZERS address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${SANITIZERS} -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -Wall -Wextra)

file(GLOB DECODER_SOURCES CONFIGURE_DEPENDS ${TETSPRAY_ROOT}/decoder/*.cpp)
add_library(fuzz_decoder STATIC ${DECODER_SOURCES})
target_include_directories(fuzz_decoder PUBLIC ${TETSPRAY_ROOT})

find_package(ZLIB REQUIRED)
find_path(GLM_INCLUDE_DIR glm/glm.hpp REQUIRED)
file(GLOB ENCODER_SOURCES CONFIGURE_DEPENDS ${TETSPRAY_ROOT}/encoder/*.cpp
     ${TETSPRAY_ROOT}/encoder/io/*.cpp ${TETSPRAY_ROOT}/encoder/stages/*.cpp
     ${TETSPRAY_ROOT}/encoder/quality/*.cpp)
add_library(fuzz_encoder STATIC ${ENCODER_SOURCES})
target_include_directories(fuzz_encoder PUBLIC ${TETSPRAY_ROOT} ${GLM_INCLUDE_DIR})
target_link_libraries(fuzz_encoder PUBLIC fuzz_decoder ZLIB::ZLIB)

function(fuzz_target name source lib)
  add_executable(${name} ${TETSPRAY_ROOT}/fuzz/${source})
  target_link_libraries(${name} PRIVATE ${lib})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${SANITIZERS})
endfunction()

fuzz_target(decoder_fuzz decoder_fuzz.cpp fuzz_decoder)
fuzz_target(roundtrip_fuzz roundtrip_fuzz.cpp fuzz_encoder)
# One reader target per format (fuzz/reader_fuzz.cpp), named as scripts/fuzz and the corpora are.
set(READERS tetgen medit mfem gmsh vtk vtu)
set(index 1)
foreach(reader ${READERS})
  fuzz_target(reader_fuzz_${reader} reader_fuzz.cpp fuzz_encoder)
  target_compile_definitions(reader_fuzz_${reader} PRIVATE TETSPRAY_FUZZ_READER=${index})
  math(EXPR index "${index} + 1")
endforeach()
