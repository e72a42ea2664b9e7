# quadcage_extract: integer-grid map -> quad mesh, self-contained (includes nothing
# else of the project; OpenMesh only builds the output). Sources are collected from this folder.
file(GLOB QUADCAGE_EXTRACT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(QUADCAGE_EXTRACT_SOURCES)
  add_library(quadcage_extract STATIC ${QUADCAGE_EXTRACT_SOURCES})
  target_include_directories(quadcage_extract PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(quadcage_extract PRIVATE OpenMeshCore)
  target_compile_definitions(quadcage_extract PRIVATE _USE_MATH_DEFINES)
else()
  # Extraction lands with the quad-extraction issue; until then the target only
  # carries the include path so the dependency direction core -> extract is fixed.
  add_library(quadcage_extract INTERFACE)
  target_include_directories(quadcage_extract INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
