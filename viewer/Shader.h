#pragma once
// A linked GLSL program (vertex + fragment). Compile or link errors throw
// std::runtime_error with the driver's log.
#include <Eigen/Core>
#include <string>

#include "GL.h"

namespace quadcage::viewer {

class Shader {
 public:
  Shader() = default;
  Shader(const std::string& vertexSource, const std::string& fragmentSource);
  ~Shader();
  Shader(const Shader&) = delete;
  Shader& operator=(const Shader&) = delete;
  Shader(Shader&& other) noexcept;
  Shader& operator=(Shader&& other) noexcept;

  void use() const;
  GLuint id() const { return program_; }

  // Setters for the program currently in use; unknown names are ignored (the
  // compiler may drop unused uniforms).
  void set(const char* name, const Eigen::Matrix4f& value) const;
  void set(const char* name, const Eigen::Matrix3f& value) const;
  void set(const char* name, const Eigen::Vector3f& value) const;
  void set(const char* name, float value) const;
  void set(const char* name, int value) const;

 private:
  GLuint program_ = 0;
};

}  // namespace quadcage::viewer
