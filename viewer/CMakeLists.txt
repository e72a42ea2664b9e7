# quadcage-viewer: GLFW + Dear ImGui + OpenGL 3.3 core shell over quadcage_core.
# OpenGL prototypes come straight from libGL (GLVND/Mesa): no loader, GL_GLEXT_PROTOTYPES.
add_executable(quadcage-viewer
  main.cpp
  ViewerApp.cpp
  Window.cpp
  Camera.cpp
  Shader.cpp
  MeshRenderer.cpp
  RenderData.cpp
  LoadedMesh.cpp
  SubdivisionPreview.cpp
  FieldData.cpp
  FieldRenderer.cpp
  ParamData.cpp
  ParamRenderer.cpp
  SmoothOptimizerData.cpp
  SmoothOptimizer.cpp
  OverlayGL.cpp
  CageData.cpp
  CageRenderer.cpp
  Offscreen.cpp
  Scene.cpp
  Screenshot.cpp
  BakeData.cpp
  BakeRenderer.cpp
  BrushData.cpp
  BrushRenderer.cpp
  LiveBrush.cpp
  EditData.cpp
  SelectionRenderer.cpp)
target_compile_definitions(quadcage-viewer PRIVATE GL_GLEXT_PROTOTYPES)
find_package(Threads REQUIRED)
target_link_libraries(quadcage-viewer PRIVATE
  quadcage_core
  glfw
  OpenGL::GL
  PkgConfig::IMGUI
  PkgConfig::OIIO
  CLI11::CLI11
  Threads::Threads
  ${CMAKE_DL_LIBS})
