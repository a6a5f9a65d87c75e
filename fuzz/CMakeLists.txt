# The libFuzzer target of issue 9 (clang only): segment_fuzzer over the file -> pipeline path, and
# make_seed_corpus, which writes its seed corpus from the generator. Two ways in:
#  - from the top CMakeLists.txt with -DPCL_DECORATION_FUZZ=ON (if(PCL_DECORATION_FUZZ) add_subdirectory(fuzz));
#  - on its own, as scripts/fuzz.sh does: cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
#    (this folder then builds the library from its parent, with tests, examples and benchmarks off).
# Either way the library is instrumented for coverage (-fsanitize=fuzzer-no-link) and everything
# runs under AddressSanitizer and UndefinedBehaviorSanitizer (findings are fatal).
cmake_minimum_required(VERSION 3.16)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(pcl_decoration_fuzz LANGUAGES C CXX)
  set(PCL_DECORATION_BUILD_TESTS OFF)
  set(PCL_DECORATION_BUILD_EXAMPLES OFF)
  set(PCL_DECORATION_BUILD_BENCHMARKS OFF)
  set(PCL_DECORATION_BUILD_PYTHON OFF)  # an ASan-built extension needs the ASan runtime preloaded into python3
  set(PCL_DECORATION_FUZZ OFF)  # the parent must not come back here
  add_subdirectory(.. pcl_decoration)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "The fuzzer needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "-DCMAKE_C_COMPILER=clang (found ${CMAKE_CXX_COMPILER_ID}).")
endif()

set(PCL_DECORATION_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
foreach(library pcl_decoration pcl_decoration_io)
  # The fuzzer segments pcl::PointXYZ clouds only: the stages are instantiated for it alone.
  target_compile_definitions(${library} PRIVATE PCL_DECORATION_INSTANTIATE_XYZ_ONLY)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link ${PCL_DECORATION_FUZZ_SANITIZERS})
  target_link_options(${library} PUBLIC -fsanitize=address,undefined)
endforeach()

add_executable(segment_fuzzer segment_fuzzer.cpp)
target_compile_options(segment_fuzzer PRIVATE -fsanitize=fuzzer ${PCL_DECORATION_FUZZ_SANITIZERS})
target_link_options(segment_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(segment_fuzzer PRIVATE pcl_decoration pcl_decoration_io)

add_executable(make_seed_corpus make_seed_corpus.cpp)
target_compile_options(make_seed_corpus PRIVATE ${PCL_DECORATION_FUZZ_SANITIZERS})
target_link_libraries(make_seed_corpus PRIVATE pcl_decoration pcl_decoration_io)
