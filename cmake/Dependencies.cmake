# How each Debian package is found; see README "Dependencies". Several packages ship
# broken or no CMake configs, hence the hand-made IMPORTED targets.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(OpenMesh REQUIRED CONFIG)   # no version file: do not pass a version
find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# CGAL 5.5 is header-only (AABB trees for the quad-mesh distances); the config pulls in GMP/MPFR.
find_package(CGAL REQUIRED CONFIG)

# OpenSubdiv: its CMake config names static libraries Debian does not package.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/version.h REQUIRED)
find_library(OPENSUBDIV_CPU_LIBRARY osdCPU REQUIRED)
add_library(quadcage_opensubdiv INTERFACE IMPORTED)
target_include_directories(quadcage_opensubdiv INTERFACE ${OPENSUBDIV_INCLUDE_DIR})
target_link_libraries(quadcage_opensubdiv INTERFACE ${OPENSUBDIV_CPU_LIBRARY})

# CHOLMOD (SuiteSparse 5.x): no CMake config and no pkg-config file.
if(QUADCAGE_USE_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  add_library(quadcage_cholmod INTERFACE IMPORTED)
  target_include_directories(quadcage_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
  foreach(lib cholmod suitesparseconfig amd colamd camd ccolamd)
    find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
    target_link_libraries(quadcage_cholmod INTERFACE ${SUITESPARSE_${lib}_LIBRARY})
  endforeach()
  target_compile_definitions(quadcage_cholmod INTERFACE QUADCAGE_HAVE_CHOLMOD=1)
endif()

if(QUADCAGE_BUILD_VIEWER)
  find_package(glfw3 3.3 REQUIRED CONFIG)
  find_package(OpenGL REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()
# OpenImageIO: the viewer's screenshots and core/bake's maps. Its own CMake config is
# broken on Debian 12 (names /usr/include/opencv4). Core does not link it: loading its
# ~260 shared libraries costs about a second per process, so the bake loads it with
# dlopen through a small module (core/bake/oiio, see core/bake/ImageFiles.h).
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
if(QUADCAGE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(QUADCAGE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
