#include "ParamRenderer.h"

#include <algorithm>
#include <vector>

#include "Style.h"

namespace quadcage::viewer {

namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in float aFlag;
uniform mat4 uView;
uniform mat4 uProjection;
out vec3 vViewPosition;
out vec3 vViewNormal;
out vec2 vUv;
flat out int vFlag;
void main() {
  vec4 p = uView * vec4(aPosition, 1.0);
  vViewPosition = p.xyz;
  vViewNormal = mat3(uView) * aNormal;
  vUv = aUv;
  vFlag = int(aFlag + 0.5);
  gl_Position = uProjection * p;
}
)";

// Lighting as MeshRenderer's surface. The grid: the distance to the nearest integer
// u (and v) divided by the screen-space gradient length of u (the length of
// (dFdx, dFdy), an isotropic fwidth) is the distance in pixels to the grid line; the
// line covers uLineWidth pixels with a one-pixel linear ramp. Where a cell shrinks to a
// few pixels (far away, grazing angles) the lines fade out instead of turning the
// surface dark. The uv is linear inside a triangle and the derivatives are taken per
// triangle, so the jumps across the cut graph do not show.
const char* kFragment = R"(#version 330 core
in vec3 vViewPosition;
in vec3 vViewNormal;
in vec2 vUv;
flat in int vFlag;
uniform int uFlat;
uniform int uChecker;
uniform int uLines;
uniform float uAmbient;
uniform float uLineWidth;
uniform vec3 uColour;
uniform vec3 uCheckerA;
uniform vec3 uCheckerB;
uniform vec3 uLine;
uniform vec3 uFlipped;
uniform vec3 uDegenerate;
out vec4 fragColour;
void main() {
  if (vFlag == 1) { fragColour = vec4(uFlipped, 1.0); return; }
  if (vFlag == 2) { fragColour = vec4(uDegenerate, 1.0); return; }
  vec3 n = (uFlat != 0) ? cross(dFdx(vViewPosition), dFdy(vViewPosition)) : vViewNormal;
  n = (dot(n, n) > 0.0) ? normalize(n) : vec3(0.0, 0.0, 1.0);
  vec3 toEye = normalize(-vViewPosition);
  if (dot(n, toEye) < 0.0) n = -n;
  vec3 key = normalize(vec3(-0.45, 0.55, 0.70));
  vec3 fill = normalize(vec3(0.60, -0.25, 0.75));
  float diffuse = 0.75 * max(dot(n, key), 0.0) + 0.35 * max(dot(n, fill), 0.0);
  float specular = pow(max(dot(n, normalize(key + toEye)), 0.0), 40.0);
  vec3 base = uColour;
  if (uChecker != 0) {
    vec2 cell = floor(vUv);
    base = mod(cell.x + cell.y, 2.0) < 0.5 ? uCheckerA : uCheckerB;
  }
  vec3 c = min(base * (uAmbient + (1.0 - uAmbient) * diffuse) + vec3(0.15 * specular), vec3(1.0));
  if (uLines != 0) {
    vec2 gx = dFdx(vUv), gy = dFdy(vUv);
    vec2 perPixel = max(sqrt(gx * gx + gy * gy), vec2(1e-8));  // uv units per pixel, for u and v
    vec2 pixels = abs(fract(vUv + 0.5) - 0.5) / perPixel;       // distance to the nearest grid line
    vec2 cover = clamp(0.5 * uLineWidth + 0.5 - pixels, 0.0, 1.0);
    vec2 fade = 1.0 - smoothstep(0.2, 0.4, perPixel);            // cells of 5 px down to 2.5 px
    c = mix(c, uLine, max(cover.x * fade.x, cover.y * fade.y));
  }
  fragColour = vec4(c, 1.0);
}
)";

Eigen::Vector3f toVector(const std::array<float, 3>& c) { return {c[0], c[1], c[2]}; }
Eigen::Vector3f toVector(const std::array<uint8_t, 3>& c) { return toVector(style::toFloat(c)); }

}  // namespace

ParamRenderer::ParamRenderer() : shader_(kVertex, kFragment) {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(4, buffers_);
  glBindVertexArray(vao_);
  const GLint sizes[4] = {3, 3, 2, 1};
  for (GLuint i = 0; i < 4; ++i) {
    glBindBuffer(GL_ARRAY_BUFFER, buffers_[i]);
    glEnableVertexAttribArray(i);
    glVertexAttribPointer(i, sizes[i], GL_FLOAT, GL_FALSE, 0, nullptr);
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

ParamRenderer::~ParamRenderer() {
  glDeleteBuffers(4, buffers_);
  glDeleteVertexArrays(1, &vao_);
}

void ParamRenderer::upload(const ParamDrawData& data) {
  const std::vector<float>* arrays[4] = {&data.positions, &data.normals, &data.uvs, &data.flags};
  for (int i = 0; i < 4; ++i) {
    glBindBuffer(GL_ARRAY_BUFFER, buffers_[i]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(arrays[i]->size() * sizeof(float)), arrays[i]->data(),
                 GL_STATIC_DRAW);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  cornerCount_ = static_cast<GLsizei>(3 * data.triangleCount());
}

void ParamRenderer::clear() { cornerCount_ = 0; }

void ParamRenderer::draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
                         const DrawOptions& options) const {
  if (empty() || width <= 0 || height <= 0) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glEnable(GL_POLYGON_OFFSET_FILL);  // as MeshRenderer's fill: the wireframe and overlays win
  glPolygonOffset(1.0f, 1.0f);
  shader_.use();
  shader_.set("uView", view);
  shader_.set("uProjection", projection);
  shader_.set("uFlat", options.shading == Shading::Flat ? 1 : 0);
  shader_.set("uChecker", options.paramStyle != ParamStyle::Lines ? 1 : 0);
  shader_.set("uLines", options.paramStyle != ParamStyle::Checker ? 1 : 0);
  shader_.set("uAmbient", style::kAmbient);
  // 1.5 px at 768 px image height, like the other overlays sized by the height.
  shader_.set("uLineWidth", std::max(1.2f, 1.5f * static_cast<float>(height) / 768.0f));
  shader_.set("uColour", toVector(style::kMeshColour));
  shader_.set("uCheckerA", toVector(style::kParamCheckerA));
  shader_.set("uCheckerB", toVector(style::kParamCheckerB));
  shader_.set("uLine", toVector(style::kParamLineRGB8));
  shader_.set("uFlipped", toVector(style::kParamFlippedRGB8));
  shader_.set("uDegenerate", toVector(style::kParamDegenerateRGB8));
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, cornerCount_);
  glBindVertexArray(0);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glUseProgram(0);
}

}  // namespace quadcage::viewer
