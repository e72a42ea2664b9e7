#pragma once
// A GLFW window with a current OpenGL 3.3 core context. Failure to create it (no
// X display, no GL 3.3) throws WindowError: the viewer's exit code 3.
#include <stdexcept>
#include <string>

struct GLFWwindow;

namespace quadcage::viewer {

class WindowError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WindowOptions {
  int width = 1280;
  int height = 800;
  bool visible = true;
  int samples = 4;  // multisampling of the default framebuffer
  std::string title = "quadcage-viewer";
};

class Window {
 public:
  explicit Window(const WindowOptions& options);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  bool shouldClose() const;
  void framebufferSize(int* width, int* height) const;
  void windowSize(int* width, int* height) const;
  void setTitle(const std::string& title);
  void swap();

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace quadcage::viewer
