# GoogleTest for the tests: GTest::gtest and GTest::gtest_main.
#
# On the host, Debian's compiled library (libgtest-dev) through find_package. For a cross
# build there is no compiled GoogleTest of the target (Debian's libgtest-dev:arm64 cannot be
# installed beside the amd64 one without multiarch), so it is compiled from the sources
# Debian's `googletest` package ships in /usr/src/googletest, with the target's compiler, as
# part of this build. The same happens on the host with -DEXCAVATOR_GTEST_FROM_SOURCE=ON.
#
# The project's warnings are never applied to GoogleTest: they are set per target
# (excavator_target_defaults), and GoogleTest's targets are not ours. SYSTEM makes its
# headers system headers for our tests, as /usr/include's are with find_package.
if(CMAKE_CROSSCOMPILING)
  set(excavator_gtest_from_source_default ON)
else()
  set(excavator_gtest_from_source_default OFF)
endif()
option(EXCAVATOR_GTEST_FROM_SOURCE
       "Compile GoogleTest from EXCAVATOR_GTEST_SOURCE_DIR (default: ON when cross-compiling)"
       ${excavator_gtest_from_source_default})
set(EXCAVATOR_GTEST_SOURCE_DIR /usr/src/googletest CACHE PATH
    "GoogleTest sources (Debian package googletest) for EXCAVATOR_GTEST_FROM_SOURCE")

if(EXCAVATOR_GTEST_FROM_SOURCE)
  if(NOT EXISTS "${EXCAVATOR_GTEST_SOURCE_DIR}/googletest/CMakeLists.txt")
    message(FATAL_ERROR "EXCAVATOR_GTEST_FROM_SOURCE: no GoogleTest sources in '${EXCAVATOR_GTEST_SOURCE_DIR}' "
                        "(install Debian's googletest package: tools/install-deps)")
  endif()
  # GoogleMock is not used; GoogleTest must not install itself with our packages.
  set(BUILD_GMOCK OFF CACHE BOOL "GoogleMock is not used" FORCE)
  set(INSTALL_GTEST OFF CACHE BOOL "GoogleTest is built for the tests only, never installed" FORCE)
  add_subdirectory("${EXCAVATOR_GTEST_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/googletest" EXCLUDE_FROM_ALL SYSTEM)
  if(NOT TARGET GTest::gtest OR NOT TARGET GTest::gtest_main)
    message(FATAL_ERROR "${EXCAVATOR_GTEST_SOURCE_DIR} defines no GTest::gtest / GTest::gtest_main targets "
                        "(GoogleTest 1.11 or newer is needed)")
  endif()
  # GCC 12 reports a false -Wrestrict inside libstdc++'s std::string, inlined into
  # gtest-all.cc (GCC bug 105329): GoogleTest's code, not ours, and not an error.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(gtest PRIVATE -Wno-restrict)
  endif()
  message(STATUS "GoogleTest: compiled from ${EXCAVATOR_GTEST_SOURCE_DIR} for ${CMAKE_SYSTEM_PROCESSOR}")
else()
  find_package(GTest REQUIRED)
endif()
