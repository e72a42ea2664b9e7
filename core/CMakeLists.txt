# quadcage_core: every pipeline stage. One folder per stage; sources are collected
# per folder so a new stage file needs no edit here.
set(QUADCAGE_CORE_STAGES mesh io solve field cut param local comb edit subdiv quality session bake render report)
set(QUADCAGE_CORE_SOURCES "")
foreach(stage ${QUADCAGE_CORE_STAGES})
  file(GLOB stage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  list(APPEND QUADCAGE_CORE_SOURCES ${stage_sources})
endforeach()

# CGAL's target compiles whatever links it with -frounding-math (for its interval
# filters; the plain-double AABB queries here do not need it), which would change the
# numbers of every stage: only the files that include CGAL get it, as an object library.
set(QUADCAGE_CGAL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/quality/QuadMeshQuality.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bake/SurfaceProjector.cpp)
list(REMOVE_ITEM QUADCAGE_CORE_SOURCES ${QUADCAGE_CGAL_SOURCES})
add_library(quadcage_core_cgal OBJECT ${QUADCAGE_CGAL_SOURCES})
target_include_directories(quadcage_core_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadcage_core_cgal PRIVATE OpenMeshCore Eigen3::Eigen OpenMP::OpenMP_CXX CGAL::CGAL)
target_compile_definitions(quadcage_core_cgal PRIVATE _USE_MATH_DEFINES)

add_library(quadcage_core STATIC ${QUADCAGE_CORE_SOURCES})
target_include_directories(quadcage_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadcage_core
  PUBLIC OpenMeshCore Eigen3::Eigen quadcage_extract nlohmann_json::nlohmann_json
  PRIVATE quadcage_opensubdiv OpenMP::OpenMP_CXX quadcage_core_cgal ${CMAKE_DL_LIBS})

# The OpenImageIO side of bake/ImageFiles.h, loaded with dlopen (see there): looked for
# next to the executable, then at its place in this build tree.
add_library(quadcage_imageio MODULE bake/oiio/OiioImageModule.cpp)
target_include_directories(quadcage_imageio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadcage_imageio PRIVATE PkgConfig::OIIO)
set_target_properties(quadcage_imageio PROPERTIES PREFIX "lib" OUTPUT_NAME quadcage_imageio)
add_dependencies(quadcage_core quadcage_imageio)
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/bake/ImageFiles.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  QUADCAGE_IMAGEIO_MODULE_BUILD_PATH="$<TARGET_FILE:quadcage_imageio>")
if(QUADCAGE_USE_CHOLMOD)
  target_link_libraries(quadcage_core PUBLIC quadcage_cholmod)
endif()
# OpenMesh's headers warn about their own code at -Wextra.
target_compile_definitions(quadcage_core PUBLIC _USE_MATH_DEFINES)
