# RtqDependencies.cmake — find the libraries rtq links, each failing the
# configure with the Debian package that provides it.
#
# Sets imported targets (all used PUBLIC by the rtq library):
#   PkgConfig::RTQ_FFTW3  PkgConfig::RTQ_LAPACKE  PkgConfig::RTQ_BLAS
#   PkgConfig::RTQ_CJSON  GSL::gsl  SUNDIALS::<component>  and RTQ_LIBM
# and RTQ_SUNDIALS_MAJOR (from SUNDIALS_VERSION).

# Package names can be overridden for testing the failure path, e.g.
# -DRTQ_PC_FFTW3=nosuchfftw must stop the configure with a clear message.
set(RTQ_PC_FFTW3   "fftw3"    CACHE STRING "pkg-config module for FFTW3 (double)")
set(RTQ_PC_LAPACKE "lapacke"  CACHE STRING "pkg-config module for LAPACKE")
set(RTQ_PC_CJSON   "libcjson" CACHE STRING "pkg-config module for cJSON")
mark_as_advanced(RTQ_PC_FFTW3 RTQ_PC_LAPACKE RTQ_PC_CJSON)

function(rtq_missing what debian)
  message(FATAL_ERROR
    "rtq: ${what} not found. On Debian/Ubuntu install it with:\n"
    "    sudo apt-get install ${debian}\n"
    "(or run scripts/install-deps.sh, which installs everything rtq needs)")
endfunction()

find_package(PkgConfig QUIET)
if(NOT PKG_CONFIG_FOUND)
  rtq_missing("pkg-config" "pkg-config")
endif()

# rtq_pkg(<prefix> <module> <what> <debian package>)
macro(rtq_pkg prefix module what debian)
  pkg_check_modules(${prefix} QUIET IMPORTED_TARGET ${module})
  if(NOT ${prefix}_FOUND)
    rtq_missing("${what} (pkg-config module '${module}')" "${debian}")
  endif()
  message(STATUS "rtq: ${what} ${${prefix}_VERSION} (pkg-config ${module})")
endmacro()

rtq_pkg(RTQ_FFTW3   "${RTQ_PC_FFTW3}"   "FFTW3"   "libfftw3-dev")
rtq_pkg(RTQ_LAPACKE "${RTQ_PC_LAPACKE}" "LAPACKE" "liblapacke-dev")
rtq_pkg(RTQ_CJSON   "${RTQ_PC_CJSON}"   "cJSON"   "libcjson-dev")

# A BLAS for LAPACK: Debian's alternatives-managed libblas (OpenBLAS or the
# reference one) publishes 'blas'; a plain OpenBLAS install publishes 'openblas'.
pkg_check_modules(RTQ_BLAS QUIET IMPORTED_TARGET blas)
if(NOT RTQ_BLAS_FOUND)
  pkg_check_modules(RTQ_BLAS QUIET IMPORTED_TARGET openblas)
endif()
if(NOT RTQ_BLAS_FOUND)
  rtq_missing("a BLAS (pkg-config module 'blas' or 'openblas')" "libopenblas-dev")
endif()
message(STATUS "rtq: BLAS ${RTQ_BLAS_VERSION} (${RTQ_BLAS_MODULE_NAME})")

find_package(GSL QUIET)
if(NOT GSL_FOUND)
  rtq_missing("GSL (GNU Scientific Library)" "libgsl-dev")
endif()
message(STATUS "rtq: GSL ${GSL_VERSION}")

# SUNDIALS 6.x (Debian 12) and 7.x install a CMake package config whose
# SUNDIALS::<name> targets alias the shared libraries.
set(RTQ_SUNDIALS_COMPONENTS
    cvode arkode nvecserial sunmatrixdense sunmatrixband sunlinsoldense sunlinsolband)
find_package(SUNDIALS CONFIG QUIET COMPONENTS ${RTQ_SUNDIALS_COMPONENTS})
if(NOT SUNDIALS_FOUND)
  rtq_missing("SUNDIALS (CVODE, CMake config SUNDIALSConfig.cmake)" "libsundials-dev")
endif()
if(SUNDIALS_VERSION VERSION_LESS 6.0)
  message(FATAL_ERROR "rtq: SUNDIALS ${SUNDIALS_VERSION} is too old; rtq needs 6.x "
                      "(Debian 12: libsundials-dev) or 7.x")
endif()
string(REGEX MATCH "^[0-9]+" RTQ_SUNDIALS_MAJOR "${SUNDIALS_VERSION}")
set(RTQ_SUNDIALS_TARGETS "")
foreach(comp IN LISTS RTQ_SUNDIALS_COMPONENTS)
  if(NOT TARGET SUNDIALS::${comp})
    rtq_missing("SUNDIALS component ${comp} (target SUNDIALS::${comp})" "libsundials-dev")
  endif()
  list(APPEND RTQ_SUNDIALS_TARGETS SUNDIALS::${comp})
endforeach()
if(RTQ_SUNDIALS_MAJOR GREATER_EQUAL 7 AND TARGET SUNDIALS::core)
  # 7.x moved SUNContext, SUNLogger etc. into a separate core library.
  list(APPEND RTQ_SUNDIALS_TARGETS SUNDIALS::core)
endif()
message(STATUS "rtq: SUNDIALS ${SUNDIALS_VERSION} (RTQ_SUNDIALS_MAJOR=${RTQ_SUNDIALS_MAJOR})")

find_library(RTQ_LIBM m)
if(NOT RTQ_LIBM)
  rtq_missing("the C math library libm" "libc6-dev")
endif()

# ---- static archives for the programs (RTQ_STATIC_DEPS) ----------------
# Loading shared libraries is most of a short tool's start: OpenBLAS (what
# Debian's liblapack.so.3 alternative usually is) costs about 10 ms of
# relocations, page faults and its thread pool, GSL and FFTW about 4 ms
# more, against 2 ms for a program that loads only libc (docs/performance.md,
# "Process start"). The programs (tools, tests, fuzzers) therefore link
# FFTW, GSL with its own CBLAS, LAPACKE and the reference LAPACK and BLAS
# from their Debian archives; the reference BLAS, not the alternatives'
# choice, also makes a tool's numbers the same bits on every machine,
# whatever BLAS is installed and whatever CPU OpenBLAS would dispatch on.
# At rtq's orders (matrices of at most a few hundred) it costs nothing
# measurable (docs/performance.md). cJSON (no archive in Debian) and
# SUNDIALS (rtq-sim only, runs of seconds) stay shared; librtq.so links
# everything shared, as before.
# RTQ_STATIC_LIBS: the archives, in link order, or empty when any is missing
# (then the programs link the shared libraries, and configure says so).
option(RTQ_STATIC_DEPS "Link the programs with static FFTW, GSL and reference LAPACK/BLAS" ON)
set(RTQ_STATIC_LIBS "")
if(RTQ_STATIC_DEPS)
  set(_rtq_libdir "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
  get_filename_component(_rtq_gsl_dir "${GSL_LIBRARY}" DIRECTORY)
  find_library(RTQ_FFTW3_ARCHIVE NAMES libfftw3.a HINTS ${RTQ_FFTW3_LIBRARY_DIRS})
  find_library(RTQ_GSL_ARCHIVE NAMES libgsl.a HINTS "${_rtq_gsl_dir}")
  find_library(RTQ_GSLCBLAS_ARCHIVE NAMES libgslcblas.a HINTS "${_rtq_gsl_dir}")
  find_library(RTQ_LAPACKE_ARCHIVE NAMES liblapacke.a HINTS ${RTQ_LAPACKE_LIBRARY_DIRS})
  # Debian's reference implementations (liblapack-dev, libblas-dev) sit in
  # their own directories beside the alternatives' links.
  find_library(RTQ_REFLAPACK_ARCHIVE NAMES liblapack.a
               PATHS "${_rtq_libdir}/lapack" NO_DEFAULT_PATH)
  find_library(RTQ_REFBLAS_ARCHIVE NAMES libblas.a
               PATHS "${_rtq_libdir}/blas" NO_DEFAULT_PATH)
  foreach(lib gfortran quadmath)
    execute_process(COMMAND "${CMAKE_C_COMPILER}" -print-file-name=lib${lib}.a
                    OUTPUT_VARIABLE _rtq_path OUTPUT_STRIP_TRAILING_WHITESPACE)
    string(TOUPPER ${lib} _rtq_name)
    if(IS_ABSOLUTE "${_rtq_path}" AND EXISTS "${_rtq_path}")
      set(RTQ_${_rtq_name}_ARCHIVE "${_rtq_path}")
    else()
      set(RTQ_${_rtq_name}_ARCHIVE "RTQ_${_rtq_name}_ARCHIVE-NOTFOUND")
    endif()
  endforeach()
  set(_rtq_missing "")
  foreach(a FFTW3 GSL GSLCBLAS LAPACKE REFLAPACK REFBLAS GFORTRAN QUADMATH)
    if(NOT RTQ_${a}_ARCHIVE)
      list(APPEND _rtq_missing ${a})
    endif()
  endforeach()
  if(_rtq_missing)
    message(STATUS "rtq: no static archive for ${_rtq_missing}: the programs link the "
                   "shared libraries (apt-get install libfftw3-dev libgsl-dev "
                   "liblapacke-dev liblapack-dev libblas-dev gfortran)")
  else()
    # GSL's CBLAS right after GSL: the reference BLAS archive has CBLAS too,
    # and GSL must keep running its own (as the shared build does).
    set(RTQ_STATIC_LIBS
        "${RTQ_FFTW3_ARCHIVE}" "${RTQ_GSL_ARCHIVE}" "${RTQ_GSLCBLAS_ARCHIVE}"
        "${RTQ_LAPACKE_ARCHIVE}" "${RTQ_REFLAPACK_ARCHIVE}" "${RTQ_REFBLAS_ARCHIVE}"
        "${RTQ_GFORTRAN_ARCHIVE}" "${RTQ_QUADMATH_ARCHIVE}")
    message(STATUS "rtq: programs link FFTW, GSL, LAPACKE and the reference "
                   "LAPACK/BLAS statically")
  endif()
endif()
