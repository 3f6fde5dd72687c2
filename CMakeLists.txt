# alley: one configure, one build: the host programs, the tests and the AVR firmware images.
cmake_minimum_required(VERSION 3.20)
project(alley VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra)
# ./alley test --sanitize: the host code (not the AVR images) with AddressSanitizer, LeakSanitizer
# and UBSan, where undefined behaviour ends the program (a second build tree, build-sanitize/).
option(ALLEY_SANITIZE "host code with ASan, LSan and UBSan (-fno-sanitize-recover)" OFF)
if(ALLEY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(ExternalProject)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMAVR REQUIRED IMPORTED_TARGET simavr)
pkg_check_modules(LIBELF REQUIRED IMPORTED_TARGET libelf)
find_package(toml11 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

# --- AVR images, cross-built with avr-gcc/avr-g++ through the toolchain file ---
# alley_avr_project(NAME SOURCE_DIR BINARY_DIR): a project of its own for the ATmega128.
function(alley_avr_project name source_dir binary_dir)
  ExternalProject_Add(${name}
    SOURCE_DIR ${source_dir}
    BINARY_DIR ${binary_dir}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/cmake/avr-toolchain.cmake
               -DCMAKE_BUILD_TYPE=MinSizeRel
               -DCMAKE_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    USES_TERMINAL_BUILD ON)
endfunction()
# The node firmware (firmware/).
set(ALLEY_FIRMWARE_DIR ${CMAKE_BINARY_DIR}/firmware-avr)
alley_avr_project(firmware-avr ${CMAKE_SOURCE_DIR}/firmware ${ALLEY_FIRMWARE_DIR})
# The probe images: bare C programs that test the chip models (tests/probes).
set(ALLEY_PROBES_DIR ${CMAKE_BINARY_DIR}/probes-avr)
alley_avr_project(probes-avr ${CMAKE_SOURCE_DIR}/tests/probes ${ALLEY_PROBES_DIR})

# --- ./alley fuzz: a build tree of its own (build-fuzz/), clang only ------------
# With -DALLEY_FUZZ=ON every host library is compiled with libFuzzer's coverage, ASan and
# UBSan (a report aborts) and tests/fuzz links its harnesses with libFuzzer.
option(ALLEY_FUZZ "build the libFuzzer harnesses of tests/fuzz (clang; a separate build tree)" OFF)
if(ALLEY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ALLEY_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -fsanitize-coverage-ignorelist=${CMAKE_SOURCE_DIR}/tests/fuzz/coverage_ignore.txt)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- host ---------------------------------------------------------------------
# --version of the C++ programs: build/generated/alley_version.hpp (version and git revision),
# re-made at every build by cmake/version.cmake and written only when it changes.
# Also made once at configure time, so that a configured tree that was never built (./alley tidy
# reads compile_commands.json only) has the header its sources include.
set(ALLEY_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/alley_version.hpp)
set(ALLEY_VERSION_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
    -DOUTPUT=${ALLEY_VERSION_HEADER} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake)
execute_process(COMMAND ${ALLEY_VERSION_COMMAND} COMMAND_ERROR_IS_FATAL ANY)
add_custom_target(alley-version ALL
  COMMAND ${ALLEY_VERSION_COMMAND}
  BYPRODUCTS ${ALLEY_VERSION_HEADER} COMMENT "Version header (git revision) for --version" VERBATIM)
# alley_versioned(TARGET): TARGET's sources may include "alley_version.hpp".
function(alley_versioned target)
  target_include_directories(${target} PRIVATE ${CMAKE_BINARY_DIR}/generated)
  add_dependencies(${target} alley-version)
endfunction()
add_subdirectory(hal)
set(ALLEY_HOST_BUILD ON)
add_subdirectory(firmware)
add_subdirectory(host-sim)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
