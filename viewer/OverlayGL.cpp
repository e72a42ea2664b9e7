#include "OverlayGL.h"

#include <algorithm>
#include <cstdint>
#include <string>

namespace quadcage::viewer {

namespace {

// Moves a view-space point toward the eye by uLift world units (never past it).
const char* kLiftFunction = R"(
vec4 liftedClip(vec3 p) {
  vec4 v = uView * vec4(p, 1.0);
  float d = length(v.xyz);
  if (d > 0.0) v.xyz *= max(0.05, 1.0 - uLift / d);
  return uProjection * v;
}
)";

// One vertex of a segment's quad: this end P, the other end Q, which side (+1/-1).
// The quad is uWidth pixels wide and has square caps of half that length.
const char* kThickVertexHead = R"(#version 330 core
layout(location = 0) in vec3 aP;
layout(location = 1) in vec3 aQ;
layout(location = 2) in float aSide;
layout(location = 3) in vec3 aColour;
layout(location = 4) in float aWidth;
uniform mat4 uView;
uniform mat4 uProjection;
uniform vec2 uViewport;
uniform float uWidth;
uniform float uLift;
out vec3 vColour;
)";
const char* kThickVertexMain = R"(
void main() {
  vec4 a = liftedClip(aP);
  vec4 b = liftedClip(aQ);
  vec2 halfView = 0.5 * uViewport;
  vec2 sa = a.xy / max(a.w, 1e-6) * halfView;
  vec2 sb = b.xy / max(b.w, 1e-6) * halfView;
  vec2 d = sb - sa;
  float len = length(d);
  vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  vec2 perp = vec2(-dir.y, dir.x);
  vec2 offset = (aSide * perp - dir) * (0.5 * uWidth * aWidth);
  a.xy += offset / halfView * a.w;
  gl_Position = a;
  vColour = aColour;
}
)";

const char* kThickFragment = R"(#version 330 core
in vec3 vColour;
out vec4 fragColour;
void main() { fragColour = vec4(vColour, 1.0); }
)";

const char* kPointVertexHead = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aColour;
layout(location = 2) in float aShape;
uniform mat4 uView;
uniform mat4 uProjection;
uniform float uLift;
uniform float uSize;
out vec3 vColour;
flat out int vShape;
)";
const char* kPointVertexMain = R"(
void main() {
  gl_Position = liftedClip(aPosition);
  gl_PointSize = uSize;
  vColour = aColour;
  vShape = aShape > 0.5 ? 1 : 0;
}
)";

// Disc with a dark outline (shape 0) or square with a white outline (shape 1); the
// centre is exactly the point's colour.
const char* kPointFragment = R"(#version 330 core
in vec3 vColour;
flat in int vShape;
out vec4 fragColour;
void main() {
  vec2 q = gl_PointCoord * 2.0 - 1.0;
  vec3 c;
  if (vShape == 0) {
    float r = length(q);
    if (r > 1.0) discard;
    c = r > 0.68 ? vec3(0.04, 0.04, 0.05) : vColour;
  } else {
    float r = max(abs(q.x), abs(q.y));
    c = r > 0.66 ? vec3(1.0) : vColour;
  }
  fragColour = vec4(c, 1.0);
}
)";

const char* kUnlitVertexHead = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
uniform mat4 uView;
uniform mat4 uProjection;
uniform float uLift;
)";
const char* kUnlitVertexMain = R"(
void main() { gl_Position = liftedClip(aPosition); }
)";
const char* kUnlitFragment = R"(#version 330 core
uniform vec3 uColour;
out vec4 fragColour;
void main() { fragColour = vec4(uColour, 1.0); }
)";

}  // namespace

Shader makeUnlitTriangleShader() {
  return Shader(std::string(kUnlitVertexHead) + kLiftFunction + kUnlitVertexMain, kUnlitFragment);
}

Shader makeThickLineShader() {
  return Shader(std::string(kThickVertexHead) + kLiftFunction + kThickVertexMain, kThickFragment);
}

Shader makePointShader() {
  return Shader(std::string(kPointVertexHead) + kLiftFunction + kPointVertexMain, kPointFragment);
}

void useThickLineShader(const Shader& shader, const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection,
                        int width, int height) {
  shader.use();
  shader.set("uView", view);
  shader.set("uProjection", projection);
  glUniform2f(glGetUniformLocation(shader.id(), "uViewport"), static_cast<float>(width), static_cast<float>(height));
}

LineBatch::LineBatch() {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vertices_);
  glGenBuffers(1, &indices_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  const GLsizei stride = 11 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(7 * sizeof(float)));
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(10 * sizeof(float)));
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

LineBatch::~LineBatch() {
  glDeleteBuffers(1, &vertices_);
  glDeleteBuffers(1, &indices_);
  glDeleteVertexArrays(1, &vao_);
}

void LineBatch::upload(const std::vector<float>& segments) {
  // Segment (a, b, rgb, width) -> four quad corners (P, Q, side, rgb, width) and two
  // triangles; segment s owns indices [6 s, 6 s + 6).
  const size_t n = segments.size() / kSegmentFloats;
  std::vector<float> vertices;
  vertices.reserve(n * 44);
  std::vector<uint32_t> indices;
  indices.reserve(n * 6);
  auto corner = [&](const float* p, const float* q, float side, const float* rgb) {
    vertices.insert(vertices.end(), p, p + 3);
    vertices.insert(vertices.end(), q, q + 3);
    vertices.push_back(side);
    vertices.insert(vertices.end(), rgb, rgb + 4);  // colour and width
  };
  for (size_t s = 0; s < n; ++s) {
    const float* a = &segments[kSegmentFloats * s];
    const float* b = a + 3;
    const float* rgb = a + 6;
    const uint32_t base = static_cast<uint32_t>(4 * s);
    // At b the direction is reversed, so side -1 there is side +1 at a.
    corner(a, b, +1.0f, rgb);  // base + 0: a, left
    corner(a, b, -1.0f, rgb);  // base + 1: a, right
    corner(b, a, +1.0f, rgb);  // base + 2: b, right
    corner(b, a, -1.0f, rgb);  // base + 3: b, left
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + i);
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  indexCount_ = static_cast<GLsizei>(indices.size());
}

void LineBatch::draw(const Shader& thick, float widthPixels, float lift, size_t first, size_t count) const {
  const size_t total = segments();
  if (first >= total) return;
  count = std::min(count, total - first);
  if (count == 0) return;
  thick.set("uWidth", widthPixels);
  thick.set("uLift", lift);
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(6 * count), GL_UNSIGNED_INT,
                 reinterpret_cast<void*>(6 * first * sizeof(uint32_t)));
  glBindVertexArray(0);
}

PointBatch::PointBatch() {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &buffer_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, buffer_);
  const GLsizei stride = static_cast<GLsizei>(kPointFloats * sizeof(float));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

PointBatch::~PointBatch() {
  glDeleteBuffers(1, &buffer_);
  glDeleteVertexArrays(1, &vao_);
}

void PointBatch::upload(const std::vector<float>& points) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(points.size() * sizeof(float)), points.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  count_ = static_cast<GLsizei>(points.size() / kPointFloats);
}

void PointBatch::draw(const Shader& points, const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection,
                      float sizePixels, float lift) const {
  if (count_ == 0) return;
  glEnable(GL_PROGRAM_POINT_SIZE);
  points.use();
  points.set("uView", view);
  points.set("uProjection", projection);
  points.set("uLift", lift);
  points.set("uSize", sizePixels);
  glBindVertexArray(vao_);
  glDrawArrays(GL_POINTS, 0, count_);
  glBindVertexArray(0);
  glDisable(GL_PROGRAM_POINT_SIZE);
}

}  // namespace quadcage::viewer
