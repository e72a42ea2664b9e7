# Unit, property and end-to-end tests. Every tests/test_*.cpp goes into one binary
# (no OpenImageIO there: linking it costs ~0.5 s per process start).
file(GLOB QUADCAGE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(quadcage_tests ${QUADCAGE_TEST_SOURCES} TestPaths.cpp TestMeshes.cpp SampleMaps.cpp)
target_link_libraries(quadcage_tests PRIVATE quadcage_core GTest::gtest_main OpenMP::OpenMP_CXX)
target_include_directories(quadcage_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(quadcage_tests PRIVATE
  QUADCAGE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
  QUADCAGE_CLI_PATH="$<TARGET_FILE:quadcage>")
add_dependencies(quadcage_tests quadcage)
gtest_discover_tests(quadcage_tests DISCOVERY_TIMEOUT 60)

# Viewer tests open a real window under Xvfb; xvfb-run races when run in parallel.
if(QUADCAGE_BUILD_VIEWER)
  file(GLOB QUADCAGE_VIEWER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer_*.cpp)
  if(QUADCAGE_VIEWER_TEST_SOURCES)
    add_executable(quadcage_viewer_tests ${QUADCAGE_VIEWER_TEST_SOURCES} TestPaths.cpp)
    target_link_libraries(quadcage_viewer_tests PRIVATE quadcage_core PkgConfig::OIIO GTest::gtest_main)
    target_include_directories(quadcage_viewer_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(quadcage_viewer_tests PRIVATE
      QUADCAGE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
      QUADCAGE_VIEWER_PATH="$<TARGET_FILE:quadcage-viewer>"
      QUADCAGE_CLI_PATH="$<TARGET_FILE:quadcage>")
    # The bake tests make their folders with `quadcage bake`.
    add_dependencies(quadcage_viewer_tests quadcage-viewer quadcage)
    gtest_discover_tests(quadcage_viewer_tests DISCOVERY_TIMEOUT 60
      PROPERTIES RESOURCE_LOCK xvfb)
  endif()
endif()
