# rtq — stochastic railway track-quality and vehicle-dynamics toolkit.
#
#   cmake -S . -B build && cmake --build build -j && ctest --test-dir build
#
# Options: RTQ_WERROR (ON) warnings are errors; RTQ_SANITIZE (OFF) builds
# everything with ASan+UBSan; RTQ_TESTS (ON) unit and CLI tests (needs bats);
# RTQ_FUZZ (OFF) the libFuzzer harnesses of tests/fuzz (needs clang:
# CC=clang; `make fuzz` does it all, tests/fuzz/README.md).
# Sources are picked up by glob (CONFIGURE_DEPENDS): src/<group>/*.c is the
# library (groups by domain, docs/architecture.md; headers are included by
# their bare name, every group folder is on the include path),
# tools/common/*.c the CLI helper library, tools/rtq.c and tools/rtq-*.c one
# executable each, tests/unit/test_*.c and tests/cli/*.bats one test each.
cmake_minimum_required(VERSION 3.25)
project(rtq VERSION 0.1.0
        DESCRIPTION "Stochastic railway track-quality and vehicle-dynamics toolkit"
        LANGUAGES C)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(RTQ_WERROR   "Treat compiler warnings as errors" ON)
option(RTQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RTQ_TESTS    "Build the unit and CLI tests" ON)
option(RTQ_FUZZ     "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS
               Debug Release RelWithDebInfo MinSizeRel)
endif()

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No RUNPATH in the build tree (the install strips it anyway): CMake put
# the directory of the BLAS that pkg-config names (openblas-pthread) and an
# empty entry there, which made the loader try a dozen paths under that
# directory and another dozen relative to the current directory (the empty
# entry) for every library the program needs before the system's, at every
# start, and would load a library from the current directory. It changed
# no library: libblas.so.3 is needed by liblapacke, which the RUNPATH of the
# program does not cover; every dependency is found through ld.so.cache.
set(CMAKE_SKIP_BUILD_RPATH ON)
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/bin")   # RTQ_BIN exists even before any tool

add_compile_definitions(_GNU_SOURCE)
# -Wconversion (with -Wsign-conversion, which C enables with it) is kept
# clean: an implicit size_t/int/double narrowing is a bug or gets a cast.
add_compile_options(-Wall -Wextra -Wshadow -Wmissing-prototypes -Wstrict-prototypes
                    -Wconversion)
if(RTQ_WERROR)
  add_compile_options(-Werror)
endif()
if(RTQ_SANITIZE)
  set(RTQ_SANITIZE_FLAGS
      -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_options(${RTQ_SANITIZE_FLAGS})
  add_link_options(${RTQ_SANITIZE_FLAGS})
endif()

if(RTQ_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "rtq: RTQ_FUZZ needs clang (libFuzzer): configure with CC=clang "
                        "(make fuzz does), not ${CMAKE_C_COMPILER_ID}")
  endif()
  # Everything is instrumented for coverage (fuzzer-no-link) and checked;
  # only the harnesses link libFuzzer's main.
  set(RTQ_FUZZ_FLAGS
      -fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow
      -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_compile_options(${RTQ_FUZZ_FLAGS})
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

include(RtqDependencies)

# Programs record (and load at start) only the shared libraries they call:
# librtq links every library PUBLIC, and loading OpenBLAS alone costs several
# ms (it starts its thread pool), which rtq-cat or a short rtq-irr should not
# pay. `rtq --version` still links and names them all.
# GSL reaches CBLAS through libgslcblas, its own DT_NEEDED; --as-needed would
# drop that from the line and let a later CBLAS (OpenBLAS's libblas) satisfy
# libgsl, pulling OpenBLAS into every tool and changing which BLAS GSL runs.
# So libgslcblas stays needed, ahead of the others, as it was without.
# With RTQ_STATIC_DEPS (cmake/RtqDependencies.cmake) that holds for
# librtq.so only: the programs take GSL's CBLAS from its archive.
set(RTQ_KEEP_GSLCBLAS
  "SHELL:-Wl,--push-state,--no-as-needed ${GSL_CBLAS_LIBRARY} -Wl,--pop-state")
add_link_options("LINKER:--as-needed")
if(NOT RTQ_STATIC_LIBS)
  add_link_options("${RTQ_KEEP_GSLCBLAS}")
endif()

# ---- the library --------------------------------------------------------
file(GLOB RTQ_LIB_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/*/*.c")
if(NOT RTQ_LIB_SOURCES)
  message(FATAL_ERROR "rtq: no sources in src/*/")
endif()
file(GLOB RTQ_LIB_ENTRIES LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/*")
set(RTQ_LIB_GROUPS "")
foreach(entry IN LISTS RTQ_LIB_ENTRIES)
  if(IS_DIRECTORY "${entry}")
    list(APPEND RTQ_LIB_GROUPS "${entry}")
  endif()
endforeach()
# One set of position-independent objects makes both librtq.a (linked into
# the tools) and librtq.so (installed for C programs, docs/library.md).
add_library(rtq_objects OBJECT ${RTQ_LIB_SOURCES})
set_target_properties(rtq_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
# PIC alone would stop GCC inlining and specialising the library's own
# global functions (they could be interposed in a shared object); nothing
# in rtq relies on interposing them, so keep the code the static build had.
target_compile_options(rtq_objects PRIVATE -fno-semantic-interposition)
# The root locus's QR sweeps (rtq_modal_hqr.c, docs/performance.md) are
# short loops that only -O3 vectorises; the same result bit for bit, 8 %
# less time. (A later -O wins over the build type's.)
set_source_files_properties("${CMAKE_SOURCE_DIR}/src/vehicle/rtq_modal_hqr.c"
  TARGET_DIRECTORY rtq_objects PROPERTIES COMPILE_OPTIONS -O3)
target_include_directories(rtq_objects PUBLIC ${RTQ_LIB_GROUPS})
target_compile_definitions(rtq_objects PUBLIC
  RTQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  RTQ_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/rtq"
  RTQ_VERSION_STRING="${PROJECT_VERSION}"
  RTQ_SUNDIALS_MAJOR=${RTQ_SUNDIALS_MAJOR})
set(RTQ_SHARED_DEPS
  PkgConfig::RTQ_FFTW3
  GSL::gsl
  PkgConfig::RTQ_LAPACKE
  PkgConfig::RTQ_BLAS
  ${RTQ_SUNDIALS_TARGETS}
  PkgConfig::RTQ_CJSON
  ${RTQ_LIBM})
# The objects take the libraries' headers; each library below links its own
# set: librtq.so the shared libraries, librtq.a (the programs') the static
# archives of RTQ_STATIC_LIBS where configure found them.
# (Headers only: linking the object library, even PRIVATE, would put the
# shared libraries on every program's line too; CMake 3.25 has no
# $<COMPILE_ONLY>.)
foreach(dep IN LISTS RTQ_SHARED_DEPS)
  if(TARGET ${dep})
    target_include_directories(rtq_objects PRIVATE
      $<TARGET_PROPERTY:${dep},INTERFACE_INCLUDE_DIRECTORIES>)
    target_compile_definitions(rtq_objects PRIVATE
      $<TARGET_PROPERTY:${dep},INTERFACE_COMPILE_DEFINITIONS>)
    target_compile_options(rtq_objects PRIVATE
      $<TARGET_PROPERTY:${dep},INTERFACE_COMPILE_OPTIONS>)
  endif()
endforeach()
add_library(rtq STATIC)
if(RTQ_STATIC_LIBS)
  # The version strings are referenced weakly (src/util/rtq_version.c), and
  # a weak reference pulls no member out of an archive: -u does, for the
  # three small objects that hold them (no start-up cost in a static link).
  target_link_libraries(rtq PUBLIC rtq_objects ${RTQ_STATIC_LIBS}
    ${RTQ_SUNDIALS_TARGETS} PkgConfig::RTQ_CJSON ${RTQ_LIBM})
  target_link_options(rtq INTERFACE
    "LINKER:-u,fftw_version" "LINKER:-u,gsl_version" "LINKER:-u,LAPACKE_ilaver")
else()
  target_link_libraries(rtq PUBLIC rtq_objects ${RTQ_SHARED_DEPS})
endif()
add_library(rtq_shared SHARED)
target_link_libraries(rtq_shared PUBLIC rtq_objects ${RTQ_SHARED_DEPS})
if(RTQ_STATIC_LIBS)
  target_link_options(rtq_shared PRIVATE "${RTQ_KEEP_GSLCBLAS}")
endif()
set_target_properties(rtq_shared PROPERTIES
  OUTPUT_NAME rtq
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

# ---- the tools ------------------------------------------------------------
file(GLOB RTQ_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tools/common/*.c")
set(RTQ_TOOL_LIBS rtq)
if(RTQ_CLI_SOURCES)
  add_library(rtqcli STATIC ${RTQ_CLI_SOURCES})
  target_include_directories(rtqcli PUBLIC "${CMAKE_SOURCE_DIR}/tools/common")
  target_link_libraries(rtqcli PUBLIC rtq)
  set(RTQ_TOOL_LIBS rtqcli rtq)
endif()

file(GLOB RTQ_TOOL_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_SOURCE_DIR}/tools/rtq.c" "${CMAKE_SOURCE_DIR}/tools/rtq-*.c")
set(RTQ_TOOLS "")
foreach(src IN LISTS RTQ_TOOL_SOURCES)
  get_filename_component(tool "${src}" NAME_WE)
  if(tool STREQUAL "rtq")
    set(tool rtq-dispatch)   # "rtq" is the library target; the file is still bin/rtq
    add_executable(${tool} "${src}")
    set_target_properties(${tool} PROPERTIES OUTPUT_NAME rtq)
  else()
    add_executable(${tool} "${src}")
  endif()
  target_include_directories(${tool} PRIVATE "${CMAKE_SOURCE_DIR}/tools/common")
  target_link_libraries(${tool} PRIVATE ${RTQ_TOOL_LIBS})
  list(APPEND RTQ_TOOLS ${tool})
endforeach()

# ---- man pages ----------------------------------------------------------
# One page per tool, generated from its --help by help2man (cmake/man-page.sh),
# installed into share/man/man1. Without help2man the build goes on without
# them and says so.
find_program(RTQ_HELP2MAN help2man)
set(RTQ_MAN_PAGES "")
if(RTQ_HELP2MAN)
  set(RTQ_MAN_DIR "${CMAKE_BINARY_DIR}/man/man1")
  file(MAKE_DIRECTORY "${RTQ_MAN_DIR}")
  foreach(tool IN LISTS RTQ_TOOLS)
    get_target_property(page ${tool} OUTPUT_NAME)
    if(NOT page)
      set(page ${tool})
    endif()
    add_custom_command(OUTPUT "${RTQ_MAN_DIR}/${page}.1"
      COMMAND sh "${CMAKE_SOURCE_DIR}/cmake/man-page.sh" "${RTQ_HELP2MAN}"
              "$<TARGET_FILE:${tool}>" "${RTQ_MAN_DIR}/${page}.1"
      DEPENDS ${tool} "${CMAKE_SOURCE_DIR}/cmake/man-page.sh"
      COMMENT "" VERBATIM)
    list(APPEND RTQ_MAN_PAGES "${RTQ_MAN_DIR}/${page}.1")
  endforeach()
  add_custom_target(man-pages ALL DEPENDS ${RTQ_MAN_PAGES})
else()
  message(STATUS "help2man not found: no man pages (apt-get install help2man)")
endif()

# ---- fuzzing ------------------------------------------------------------
# One executable per tests/fuzz/fuzz_*.c in fuzz/ of the build tree; run by
# tests/fuzz/run.sh (make fuzz, .ci/run).
if(RTQ_FUZZ)
  file(GLOB RTQ_FUZZERS CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_*.c")
  foreach(src IN LISTS RTQ_FUZZERS)
    get_filename_component(exe "${src}" NAME_WE)
    add_executable(${exe} "${src}")
    set_target_properties(${exe} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
    target_include_directories(${exe} PRIVATE
      "${CMAKE_SOURCE_DIR}/tests/fuzz" "${CMAKE_SOURCE_DIR}/tools/common")
    target_link_libraries(${exe} PRIVATE ${RTQ_TOOL_LIBS})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# ---- tests --------------------------------------------------------------
if(RTQ_TESTS)
  enable_testing()
  set(RTQ_TEST_ENV "RTQ_SOURCE_DIR=${CMAKE_SOURCE_DIR}" "LC_ALL=C" "RTQ_SANITIZE=${RTQ_SANITIZE}")
  if(RTQ_SANITIZE)
    # LeakSanitizer works here (checked in this sandbox), so leaks fail tests.
    # exitcode=99: ASan's default 1 would pass for rtq's "limit exceeded".
    list(APPEND RTQ_TEST_ENV
      "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1:exitcode=99:strict_string_checks=1:detect_stack_use_after_return=1"
      "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=99")
  endif()

  # Unit tests: executables in tests/unit of the build tree (not bin/, which
  # holds exactly what is installed and is put first on PATH by CLI tests).
  file(GLOB RTQ_UNIT_TESTS CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/unit/test_*.c")
  foreach(src IN LISTS RTQ_UNIT_TESTS)
    get_filename_component(exe "${src}" NAME_WE)
    string(REGEX REPLACE "^test_" "" name "${exe}")
    add_executable(${exe} "${src}")
    set_target_properties(${exe} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/unit")
    target_include_directories(${exe} PRIVATE
      "${CMAKE_SOURCE_DIR}/tests/unit" "${CMAKE_SOURCE_DIR}/tools/common")
    target_link_libraries(${exe} PRIVATE ${RTQ_TOOL_LIBS})
    add_test(NAME unit.${name} COMMAND ${exe} WORKING_DIRECTORY "${CMAKE_BINARY_DIR}")
    set_tests_properties(unit.${name} PROPERTIES
      ENVIRONMENT "${RTQ_TEST_ENV}" TIMEOUT 600)
  endforeach()

  file(GLOB RTQ_CLI_TESTS CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/cli/*.bats")
  find_program(RTQ_BATS bats)
  if(NOT RTQ_BATS)
    rtq_missing("bats (Bash Automated Testing System, for the CLI tests; or -DRTQ_TESTS=OFF)"
                "bats")
  endif()
  foreach(bats IN LISTS RTQ_CLI_TESTS)
    get_filename_component(name "${bats}" NAME_WE)
    add_test(NAME cli.${name} COMMAND "${RTQ_BATS}" "${bats}"
             WORKING_DIRECTORY "${CMAKE_BINARY_DIR}")
    set_tests_properties(cli.${name} PROPERTIES
      ENVIRONMENT "RTQ_BIN=${CMAKE_BINARY_DIR}/bin;${RTQ_TEST_ENV}"
      TIMEOUT 600)
  endforeach()
endif()

# ---- install ------------------------------------------------------------
# Layout: bin/rtq*, lib/librtq.{a,so}, include/rtq/*.h, lib/pkgconfig/rtq.pc,
# lib/cmake/rtq/, share/rtq/{data,standards,reports,python,octave}, share/doc/rtq,
# share/man/man1/rtq*.1
# (docs/library.md). rtq_data finds share/rtq through RTQ_INSTALL_DATADIR.
if(RTQ_TOOLS)
  install(TARGETS ${RTQ_TOOLS} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()
if(RTQ_MAN_PAGES)
  install(FILES ${RTQ_MAN_PAGES} DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")
endif()
install(TARGETS rtq rtq_shared
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
file(GLOB RTQ_PUBLIC_HEADERS CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/*/*.h")
list(FILTER RTQ_PUBLIC_HEADERS EXCLUDE REGEX "_private\\.h$")
install(FILES ${RTQ_PUBLIC_HEADERS} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/rtq")
# pkg-config: the shared library by default, `--static` adds what librtq.a
# needs (SUNDIALS ships no .pc file on Debian 12, so its libraries are named).
set(RTQ_PC_SUNDIALS_LIBS "")
foreach(comp IN LISTS RTQ_SUNDIALS_COMPONENTS)
  string(APPEND RTQ_PC_SUNDIALS_LIBS " -lsundials_${comp}")
endforeach()
if(RTQ_SUNDIALS_MAJOR GREATER_EQUAL 7)
  string(APPEND RTQ_PC_SUNDIALS_LIBS " -lsundials_core")
endif()
set(RTQ_PC_BLAS "${RTQ_BLAS_MODULE_NAME}")
if(NOT RTQ_PC_BLAS)
  set(RTQ_PC_BLAS blas)
endif()
configure_file("${CMAKE_SOURCE_DIR}/cmake/rtq.pc.in" "${CMAKE_BINARY_DIR}/rtq.pc" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/rtq.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
include(CMakePackageConfigHelpers)
write_basic_package_version_file("${CMAKE_BINARY_DIR}/rtqConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
set(RTQ_CMAKE_DIR "${CMAKE_INSTALL_FULL_LIBDIR}/cmake/rtq")
file(RELATIVE_PATH RTQ_REL_LIB "${RTQ_CMAKE_DIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
file(RELATIVE_PATH RTQ_REL_INCLUDE "${RTQ_CMAKE_DIR}" "${CMAKE_INSTALL_FULL_INCLUDEDIR}/rtq")
file(RELATIVE_PATH RTQ_REL_DATA "${RTQ_CMAKE_DIR}" "${CMAKE_INSTALL_FULL_DATADIR}/rtq")
configure_file("${CMAKE_SOURCE_DIR}/cmake/rtqConfig.cmake.in"
               "${CMAKE_BINARY_DIR}/rtqConfig.cmake" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/rtqConfig.cmake"
              "${CMAKE_BINARY_DIR}/rtqConfigVersion.cmake"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/rtq")
foreach(dir data standards)
  if(IS_DIRECTORY "${CMAKE_SOURCE_DIR}/${dir}")
    install(DIRECTORY "${CMAKE_SOURCE_DIR}/${dir}/"
            DESTINATION "${CMAKE_INSTALL_DATADIR}/rtq/${dir}")
  endif()
endforeach()
# The report machinery (rtq report; docs/report.md), without a built report.
install(DIRECTORY "${CMAKE_SOURCE_DIR}/reports/" DESTINATION "${CMAKE_INSTALL_DATADIR}/rtq/reports"
        PATTERN "out" EXCLUDE)
# The stream readers for Python (numpy) and GNU Octave / MATLAB.
install(FILES "${CMAKE_SOURCE_DIR}/python/rtq_stream.py"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/rtq/python")
install(FILES "${CMAKE_SOURCE_DIR}/octave/rtq_read.m"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/rtq/octave")
if(IS_DIRECTORY "${CMAKE_SOURCE_DIR}/docs")
  install(DIRECTORY "${CMAKE_SOURCE_DIR}/docs/" DESTINATION "${CMAKE_INSTALL_DOCDIR}")
endif()
foreach(doc README.md LICENSE COPYING NEWS.md CHANGELOG.md)
  if(EXISTS "${CMAKE_SOURCE_DIR}/${doc}")
    install(FILES "${CMAKE_SOURCE_DIR}/${doc}" DESTINATION "${CMAKE_INSTALL_DOCDIR}")
  endif()
endforeach()

message(STATUS "rtq ${PROJECT_VERSION}: ${CMAKE_BUILD_TYPE}, werror=${RTQ_WERROR}, "
               "sanitize=${RTQ_SANITIZE}, tests=${RTQ_TESTS}, "
               "${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION}")
