#include "FieldRenderer.h"

#include <algorithm>
#include <cstdint>
#include <vector>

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

// Disc with a dark outline (interior singularity) or square with a white outline
// (boundary singularity); the centre is exactly the singularity colour.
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

std::string thickVertex() { return std::string(kThickVertexHead) + kLiftFunction + kThickVertexMain; }
std::string pointVertex() { return std::string(kPointVertexHead) + kLiftFunction + kPointVertexMain; }

}  // namespace

FieldRenderer::FieldRenderer() : thick_(thickVertex(), kThickFragment), points_(pointVertex(), kPointFragment) {
  for (LineBatch* batch : {&crosses_, &cut_, &features_}) {
    glGenVertexArrays(1, &batch->vao);
    glGenBuffers(1, &batch->vertices);
    glGenBuffers(1, &batch->indices);
    glBindVertexArray(batch->vao);
    glBindBuffer(GL_ARRAY_BUFFER, batch->vertices);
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
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, batch->indices);
  }
  glGenVertexArrays(1, &pointVao_);
  glGenBuffers(1, &pointBuffer_);
  glBindVertexArray(pointVao_);
  glBindBuffer(GL_ARRAY_BUFFER, pointBuffer_);
  const GLsizei stride = 7 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

FieldRenderer::~FieldRenderer() {
  for (LineBatch* batch : {&crosses_, &cut_, &features_}) {
    glDeleteBuffers(1, &batch->vertices);
    glDeleteBuffers(1, &batch->indices);
    glDeleteVertexArrays(1, &batch->vao);
  }
  glDeleteBuffers(1, &pointBuffer_);
  glDeleteVertexArrays(1, &pointVao_);
}

void FieldRenderer::uploadLines(LineBatch& batch, const std::vector<float>& segments) {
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
  glBindVertexArray(batch.vao);
  glBindBuffer(GL_ARRAY_BUFFER, batch.vertices);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  batch.indexCount = static_cast<GLsizei>(indices.size());
}

void FieldRenderer::upload(const FieldDrawData& data) {
  uploadLines(crosses_, data.crosses);
  crossLevels_ = data.crossLevels;
  uploadLines(cut_, data.cut);
  uploadLines(features_, data.featureEdges);
  glBindBuffer(GL_ARRAY_BUFFER, pointBuffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.singularities.size() * sizeof(float)),
               data.singularities.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  pointCount_ = static_cast<GLsizei>(data.singularityCount());
  meanEdge_ = data.meanEdgeLength;
  hasData_ = true;
}

void FieldRenderer::clear() {
  crosses_.indexCount = cut_.indexCount = features_.indexCount = 0;
  pointCount_ = 0;
  hasData_ = false;
}

void FieldRenderer::drawLines(const LineBatch& batch, float widthPixels, float lift, size_t firstSegment,
                              size_t segments) const {
  const size_t total = static_cast<size_t>(batch.indexCount) / 6;
  if (firstSegment >= total) return;
  segments = std::min(segments, total - firstSegment);
  if (segments == 0) return;
  thick_.set("uWidth", widthPixels);
  thick_.set("uLift", lift);
  glBindVertexArray(batch.vao);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(6 * segments), GL_UNSIGNED_INT,
                 reinterpret_cast<void*>(6 * firstSegment * sizeof(uint32_t)));
}

const CrossLevel* FieldRenderer::crossLevel(float pixelsPerWorld, float minSpacingPixels) const {
  if (crossLevels_.empty()) return nullptr;
  for (const CrossLevel& level : crossLevels_)
    if (level.spacing * pixelsPerWorld >= minSpacingPixels) return &level;
  return &crossLevels_.back();
}

void FieldRenderer::draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
                         float focusDistance, const DrawOptions& options) const {
  if (!hasData_ || width <= 0 || height <= 0) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  // Sizes follow the image height so a 320x240 test image and a 4K screenshot look alike.
  const float h = static_cast<float>(height);
  const float thin = std::max(1.0f, h / 600.0f);
  const float thick = std::max(2.5f, h / 220.0f);
  const float pointSize = std::clamp(h / 55.0f, 7.0f, 18.0f);

  thick_.use();
  thick_.set("uView", view);
  thick_.set("uProjection", projection);
  glUniform2f(glGetUniformLocation(thick_.id(), "uViewport"), static_cast<float>(width), static_cast<float>(height));
  if (options.crosses) {
    // World units to pixels at the distance the camera looks at (projection(1, 1) is
    // 1 / tan(fov_y / 2) for the perspective of Camera).
    const float pixelsPerWorld = 0.5f * h * projection(1, 1) / std::max(focusDistance, 1e-12f);
    if (const CrossLevel* level = crossLevel(pixelsPerWorld, std::max(11.0f, h / 60.0f)))
      drawLines(crosses_, thin, 0.02f * meanEdge_, level->firstSegment, level->segments);
  }
  if (options.featureEdges) drawLines(features_, thin * 1.5f, 0.15f * meanEdge_);
  if (options.cut) drawLines(cut_, thick, 0.3f * meanEdge_);

  if (options.singularities && pointCount_ > 0) {
    glEnable(GL_PROGRAM_POINT_SIZE);
    points_.use();
    points_.set("uView", view);
    points_.set("uProjection", projection);
    points_.set("uLift", 0.8f * meanEdge_);
    points_.set("uSize", pointSize);
    glBindVertexArray(pointVao_);
    glDrawArrays(GL_POINTS, 0, pointCount_);
    glDisable(GL_PROGRAM_POINT_SIZE);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace quadcage::viewer
