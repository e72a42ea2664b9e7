#include "MeshRenderer.h"

#include "Style.h"

namespace quadcage::viewer {

namespace {

const char* kSurfaceVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uView;
uniform mat4 uProjection;
out vec3 vViewPosition;
out vec3 vViewNormal;
void main() {
  vec4 p = uView * vec4(aPosition, 1.0);
  vViewPosition = p.xyz;
  vViewNormal = mat3(uView) * aNormal;  // the view matrix is a rigid motion
  gl_Position = uProjection * p;
}
)";

// Two lights fixed to the camera (a key light from the upper left, a weaker fill from
// the lower right), ambient, a little specular; two-sided. Flat shading takes the
// triangle's normal from screen-space derivatives of the position.
const char* kSurfaceFragment = R"(#version 330 core
in vec3 vViewPosition;
in vec3 vViewNormal;
uniform int uFlat;
uniform vec3 uColour;
uniform float uAmbient;
out vec4 fragColour;
void main() {
  vec3 n = (uFlat != 0) ? cross(dFdx(vViewPosition), dFdy(vViewPosition)) : vViewNormal;
  n = (dot(n, n) > 0.0) ? normalize(n) : vec3(0.0, 0.0, 1.0);
  vec3 toEye = normalize(-vViewPosition);
  if (dot(n, toEye) < 0.0) n = -n;  // two-sided: open meshes show their inside lit too
  vec3 key = normalize(vec3(-0.45, 0.55, 0.70));
  vec3 fill = normalize(vec3(0.60, -0.25, 0.75));
  float diffuse = 0.75 * max(dot(n, key), 0.0) + 0.35 * max(dot(n, fill), 0.0);
  float specular = pow(max(dot(n, normalize(key + toEye)), 0.0), 40.0);
  vec3 c = uColour * (uAmbient + (1.0 - uAmbient) * diffuse) + vec3(0.15 * specular);
  fragColour = vec4(min(c, vec3(1.0)), 1.0);
}
)";

const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
uniform mat4 uView;
uniform mat4 uProjection;
void main() {
  gl_Position = uProjection * (uView * vec4(aPosition, 1.0));
}
)";

const char* kLineFragment = R"(#version 330 core
uniform vec3 uColour;
uniform float uAlpha;
out vec4 fragColour;
void main() { fragColour = vec4(uColour, uAlpha); }
)";

Eigen::Vector3f toVector(const std::array<float, 3>& c) { return {c[0], c[1], c[2]}; }

}  // namespace

void clearToBackground() {
  glClearColor(style::kBackground[0], style::kBackground[1], style::kBackground[2], 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

MeshRenderer::MeshRenderer()
    : surface_(kSurfaceVertex, kSurfaceFragment), lines_(kLineVertex, kLineFragment) {
  glGenVertexArrays(1, &vao_);
  glGenVertexArrays(1, &edgeVao_);
  glGenBuffers(1, &positionBuffer_);
  glGenBuffers(1, &normalBuffer_);
  glGenBuffers(1, &triangleBuffer_);
  glGenBuffers(1, &edgeBuffer_);

  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, positionBuffer_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, normalBuffer_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, triangleBuffer_);

  // The edges share the position buffer but have their own index buffer (and VAO,
  // since the element buffer binding is part of the VAO state).
  glBindVertexArray(edgeVao_);
  glBindBuffer(GL_ARRAY_BUFFER, positionBuffer_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, edgeBuffer_);

  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

MeshRenderer::~MeshRenderer() {
  glDeleteBuffers(1, &positionBuffer_);
  glDeleteBuffers(1, &normalBuffer_);
  glDeleteBuffers(1, &triangleBuffer_);
  glDeleteBuffers(1, &edgeBuffer_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteVertexArrays(1, &edgeVao_);
}

void MeshRenderer::upload(const RenderData& data) {
  auto bytes = [](const auto& v) { return static_cast<GLsizeiptr>(v.size() * sizeof(v[0])); };
  glBindBuffer(GL_ARRAY_BUFFER, positionBuffer_);
  glBufferData(GL_ARRAY_BUFFER, bytes(data.positions), data.positions.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, normalBuffer_);
  glBufferData(GL_ARRAY_BUFFER, bytes(data.normals), data.normals.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindVertexArray(vao_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, bytes(data.triangles), data.triangles.data(), GL_STATIC_DRAW);
  glBindVertexArray(edgeVao_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, bytes(data.edges), data.edges.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  triangleIndexCount_ = static_cast<GLsizei>(data.triangles.size());
  edgeIndexCount_ = static_cast<GLsizei>(data.edges.size());
}

void MeshRenderer::clear() {
  triangleIndexCount_ = 0;
  edgeIndexCount_ = 0;
}

void MeshRenderer::draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection,
                        const DrawOptions& options, bool fill) const {
  if (empty()) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);

  // Push the fill back a little so the wireframe on top of it wins the depth test.
  if (fill) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    surface_.use();
    surface_.set("uView", view);
    surface_.set("uProjection", projection);
    surface_.set("uFlat", options.shading == Shading::Flat ? 1 : 0);
    surface_.set("uColour", toVector(style::kMeshColour));
    surface_.set("uAmbient", style::kAmbient);
    glBindVertexArray(vao_);
    glDrawElements(GL_TRIANGLES, triangleIndexCount_, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  if (options.wireframe && edgeIndexCount_ > 0) {
    lines_.use();
    lines_.set("uView", view);
    lines_.set("uProjection", projection);
    lines_.set("uColour", toVector(style::kWireColour));
    lines_.set("uAlpha", style::kWireAlpha);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(edgeVao_);
    glDrawElements(GL_LINES, edgeIndexCount_, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace quadcage::viewer
