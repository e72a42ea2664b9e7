#include "BakeRenderer.h"

#include <algorithm>

namespace quadcage::viewer {

namespace {

const char* kTexturedVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
uniform mat4 uView;
uniform mat4 uProjection;
out vec3 vViewPosition;
out vec3 vViewNormal;
out vec2 vUv;
void main() {
  vec4 p = uView * vec4(aPosition, 1.0);
  vViewPosition = p.xyz;
  vViewNormal = mat3(uView) * aNormal;
  vUv = aUv;
  gl_Position = uProjection * p;
}
)";

// The map's colour times a mild two-sided key light (0.6 .. 1): values stay readable
// against the legend while the shape still shows.
const char* kTexturedFragment = R"(#version 330 core
in vec3 vViewPosition;
in vec3 vViewNormal;
in vec2 vUv;
uniform sampler2D uMap;
out vec4 fragColour;
void main() {
  vec3 n = normalize(vViewNormal);
  vec3 toEye = normalize(-vViewPosition);
  if (dot(n, toEye) < 0.0) n = -n;
  vec3 key = normalize(vec3(-0.45, 0.55, 0.70));
  float light = 0.6 + 0.4 * max(dot(n, key), 0.0);
  fragColour = vec4(texture(uMap, vUv).rgb * light, 1.0);
}
)";

const char* kLegendVertex = R"(#version 330 core
layout(location = 0) in vec2 aPosition;
layout(location = 1) in vec3 aColour;
out vec3 vColour;
void main() { vColour = aColour; gl_Position = vec4(aPosition, 0.0, 1.0); }
)";

const char* kLegendFragment = R"(#version 330 core
in vec3 vColour;
out vec4 fragColour;
void main() { fragColour = vec4(vColour, 1.0); }
)";

}  // namespace

LegendRect legendRect(int width, int height) {
  LegendRect r;
  r.width = std::clamp(width / 3, 16, 360);
  r.height = std::clamp(height / 40, 6, 18);
  r.x = width - 16 - r.width;  // bottom right: the panel sits on the left
  r.y = height - 16 - r.height;
  return r;
}

BakeRenderer::BakeRenderer() : textured_(kTexturedVertex, kTexturedFragment), legend_(kLegendVertex, kLegendFragment) {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &positions_);
  glGenBuffers(1, &normals_);
  glGenBuffers(1, &uvs_);
  glBindVertexArray(vao_);
  const GLuint buffers[3] = {positions_, normals_, uvs_};
  const GLint sizes[3] = {3, 3, 2};
  for (GLuint k = 0; k < 3; ++k) {
    glBindBuffer(GL_ARRAY_BUFFER, buffers[k]);
    glEnableVertexAttribArray(k);
    glVertexAttribPointer(k, sizes[k], GL_FLOAT, GL_FALSE, 0, nullptr);
  }
  glGenVertexArrays(1, &legendVao_);
  glGenBuffers(1, &legendBuffer_);
  glBindVertexArray(legendVao_);
  glBindBuffer(GL_ARRAY_BUFFER, legendBuffer_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<const void*>(2 * sizeof(float)));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glGenTextures(1, &texture_);
}

BakeRenderer::~BakeRenderer() {
  glDeleteTextures(1, &texture_);
  glDeleteBuffers(1, &positions_);
  glDeleteBuffers(1, &normals_);
  glDeleteBuffers(1, &uvs_);
  glDeleteBuffers(1, &legendBuffer_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteVertexArrays(1, &legendVao_);
}

void BakeRenderer::upload(const BakeDrawData& data) {
  auto bytes = [](const auto& v) { return static_cast<GLsizeiptr>(v.size() * sizeof(v[0])); };
  glBindBuffer(GL_ARRAY_BUFFER, positions_);
  glBufferData(GL_ARRAY_BUFFER, bytes(data.positions), data.positions.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, normals_);
  glBufferData(GL_ARRAY_BUFFER, bytes(data.normals), data.normals.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, uvs_);
  glBufferData(GL_ARRAY_BUFFER, bytes(data.uvs), data.uvs.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  corners_ = static_cast<GLsizei>(data.cornerCount());
}

void BakeRenderer::setMap(const MapTexture& texture, const std::vector<std::array<uint8_t, 3>>& legend) {
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // PNG rows run from the top, GL's from the bottom: flip so uv (OBJ, v up) addresses it.
  std::vector<uint8_t> flipped(texture.rgb.size());
  const size_t row = static_cast<size_t>(texture.width) * 3;
  for (int y = 0; y < texture.height; ++y)
    std::copy_n(texture.rgb.begin() + static_cast<long>(static_cast<size_t>(y) * row), row,
                flipped.begin() + static_cast<long>(static_cast<size_t>(texture.height - 1 - y) * row));
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, texture.width, texture.height, 0, GL_RGB, GL_UNSIGNED_BYTE, flipped.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  hasTexture_ = true;
  legendColours_ = legend;
}

void BakeRenderer::draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
                        const DrawOptions& options) const {
  if (empty()) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  textured_.use();
  textured_.set("uView", view);
  textured_.set("uProjection", projection);
  textured_.set("uMap", 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_);
  // Pushed back a little so the wireframe drawn after it wins the depth test.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, corners_);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glBindTexture(GL_TEXTURE_2D, 0);

  if (options.bakeLegend && legendColours_.size() >= 2 && width > 0 && height > 0) {
    // Vertical strips from lo (left) to hi (right), each a flat colour of the map.
    const LegendRect r = legendRect(width, height);
    auto ndcX = [&](double px) { return static_cast<float>(2.0 * px / width - 1.0); };
    auto ndcY = [&](double py) { return static_cast<float>(1.0 - 2.0 * py / height); };
    std::vector<float> vertices;
    const size_t n = legendColours_.size();
    for (size_t k = 0; k < n; ++k) {
      const double x0 = r.x + r.width * static_cast<double>(k) / n, x1 = r.x + r.width * static_cast<double>(k + 1) / n;
      const float c[3] = {legendColours_[k][0] / 255.0f, legendColours_[k][1] / 255.0f, legendColours_[k][2] / 255.0f};
      const float quad[6][2] = {{ndcX(x0), ndcY(r.y)}, {ndcX(x1), ndcY(r.y)}, {ndcX(x1), ndcY(r.y + r.height)},
                                {ndcX(x0), ndcY(r.y)}, {ndcX(x1), ndcY(r.y + r.height)}, {ndcX(x0), ndcY(r.y + r.height)}};
      for (const auto& q : quad) vertices.insert(vertices.end(), {q[0], q[1], c[0], c[1], c[2]});
    }
    glDisable(GL_DEPTH_TEST);
    legend_.use();
    glBindVertexArray(legendVao_);
    glBindBuffer(GL_ARRAY_BUFFER, legendBuffer_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size() / 5));
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glEnable(GL_DEPTH_TEST);
  }
  glBindVertexArray(0);
}

}  // namespace quadcage::viewer
