cmake_minimum_required(VERSION 3.18)
project(e2esim VERSION 0.2 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The engine's static libraries also go into the Python module.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(E2ESIM_WERROR "Treat warnings as errors" OFF)
option(E2ESIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(E2ESIM_FUZZ "Build the libFuzzer targets (clang), instrumented, instead of the tests" OFF)
option(E2ESIM_FUZZ_ASAN "Fuzz targets with AddressSanitizer (off: UBSan only, several times faster)" ON)
if(E2ESIM_FUZZ AND NOT E2ESIM_FUZZ_ASAN)
  add_compile_options(-fsanitize=undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=undefined)
elseif(E2ESIM_SANITIZE OR E2ESIM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(E2ESIM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(BUILD_TESTING OFF CACHE BOOL "" FORCE)
endif()
add_compile_options(-Wall -Wextra)
# a·b + c contracted into fused multiply-adds where the target has them
# (GNU C++'s default, made explicit): on x86-64 only the functions compiled
# for FMA, the fast batches of engine/compile/Batch.h; the scalar engine and
# the exact batches are compiled for targets without FMA.
add_compile_options(-ffp-contract=fast)
# The math functions never set errno (nothing reads it after them): a
# square root is then one instruction, and a vector's lanes one vector
# instruction, where with errno each lane tested its argument and called
# libm (the Gaussian's square root was two fifths of the fast noise).
# The results are the same: sqrt is correctly rounded either way.
add_compile_options(-fno-math-errno)
# GCC notes that vectors passed by value change ABI with the target; the
# lane kernels' vectors never cross a call (engine/core/LaneMath.h).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-psabi)
endif()
if(E2ESIM_WERROR)
  add_compile_options(-Werror)
endif()

# Every dependency is a Debian package (tools/setup installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(pugixml REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(muparser REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
# Deflating HDF5 chunks on several threads (engine/io/Hdf5.cc): libdeflate
# writes the zlib streams HDF5's deflate filter reads, twice as fast as zlib.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)  # likewise, the LZ4 plugin's chunks

add_subdirectory(engine)
add_subdirectory(primitives)
add_subdirectory(tools)
if(E2ESIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The Python module (pybind11 and numpy from Debian), built against Debian's
# own python3; not in the sanitizer and fuzzing builds.
option(E2ESIM_PYTHON "Build the Python module e2esim" ON)
if(E2ESIM_PYTHON AND NOT E2ESIM_SANITIZE AND NOT E2ESIM_FUZZ)
  if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(tools/python)
  set(E2ESIM_PYTHON_BUILT ON)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND AND NOT E2ESIM_FUZZ AND NOT E2ESIM_SANITIZE)
  add_subdirectory(bench)
endif()
