#include "Window.h"

#include <GLFW/glfw3.h>

#include <cstdlib>
#include <string>


namespace quadcage::viewer {

namespace {

std::string gLastGlfwError;

void onGlfwError(int code, const char* description) {
  gLastGlfwError = "GLFW error " + std::to_string(code) + ": " + (description ? description : "?");
}

std::string lastError() { return gLastGlfwError.empty() ? std::string("no details") : gLastGlfwError; }

bool haveDisplay() {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  return (display && *display) || (wayland && *wayland);
}

}  // namespace

Window::Window(const WindowOptions& options) {
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit()) {
    std::string message = "cannot initialise GLFW (" + lastError() + ")";
    if (!haveDisplay()) message += ": no display: run under xvfb-run -a";
    throw WindowError(message);
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, options.samples);
  window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw WindowError("cannot create a window with an OpenGL 3.3 core context (" + lastError() + ")");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
}

Window::~Window() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool Window::shouldClose() const { return glfwWindowShouldClose(window_); }

void Window::framebufferSize(int* width, int* height) const { glfwGetFramebufferSize(window_, width, height); }

void Window::windowSize(int* width, int* height) const { glfwGetWindowSize(window_, width, height); }

void Window::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void Window::swap() { glfwSwapBuffers(window_); }

}  // namespace quadcage::viewer
