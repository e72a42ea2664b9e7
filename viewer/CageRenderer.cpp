#include "CageRenderer.h"

#include <algorithm>

#include "Style.h"

namespace quadcage::viewer {

CageRenderer::CageRenderer()
    : thick_(makeThickLineShader()), points_(makePointShader()), unlit_(makeUnlitTriangleShader()) {
  glGenVertexArrays(1, &defectVao_);
  glGenBuffers(1, &defectBuffer_);
  glBindVertexArray(defectVao_);
  glBindBuffer(GL_ARRAY_BUFFER, defectBuffer_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

CageRenderer::~CageRenderer() {
  glDeleteBuffers(1, &defectBuffer_);
  glDeleteVertexArrays(1, &defectVao_);
}

void CageRenderer::upload(const CageDrawData& data, const std::vector<float>& defects) {
  faces_.upload(data.faces);
  subdivision_.clear();
  subdivided_ = false;
  edges_.upload(data.edges);
  irregular_.upload(data.irregular);
  glBindBuffer(GL_ARRAY_BUFFER, defectBuffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(defects.size() * sizeof(float)), defects.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  defectVertices_ = static_cast<GLsizei>(defects.size() / 3);
  meanEdge_ = data.meanEdgeLength;
  hasCage_ = true;
}

void CageRenderer::uploadSubdivision(const RenderData& surface) {
  subdivision_.upload(surface);
  subdivided_ = !subdivision_.empty();
}

void CageRenderer::clearSubdivision() {
  subdivision_.clear();
  subdivided_ = false;
}

void CageRenderer::clear() {
  faces_.clear();
  clearSubdivision();
  edges_.clear();
  irregular_.clear();
  defectVertices_ = 0;
  hasCage_ = false;
}

bool CageRenderer::replacesInput(const DrawOptions& options) const {
  if (!hasCage_) return false;
  return options.cage == CageMode::Alone || (options.cage == CageMode::Over && subdivided_);
}

void CageRenderer::draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
                        const DrawOptions& options) const {
  if (!hasCage_ || width <= 0 || height <= 0) return;
  const bool over = options.cage == CageMode::Over;
  const bool alone = options.cage == CageMode::Alone;
  if (replacesInput(options)) {
    // The cage itself flat (its faces are planar-ish polygons: smooth normals would
    // hide them); its subdivision in the display's shading, with its own wireframe
    // when the display's wireframe is on (level 2 and up it would hide the shading).
    DrawOptions surface = options;
    surface.shading = subdivided_ ? options.shading : Shading::Flat;
    surface.wireframe = alone && subdivided_ && options.wireframe;
    (subdivided_ ? subdivision_ : faces_).draw(view, projection, surface);
  }

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  const float h = static_cast<float>(height);
  if (options.cageDefects && defectVertices_ > 0) {
    unlit_.use();
    unlit_.set("uView", view);
    unlit_.set("uProjection", projection);
    unlit_.set("uLift", 0.05f * meanEdge_);
    const auto c = style::toFloat(style::kCageDefectRGB8);
    unlit_.set("uColour", Eigen::Vector3f(c[0], c[1], c[2]));
    glBindVertexArray(defectVao_);
    glDrawArrays(GL_TRIANGLES, 0, defectVertices_);
    glBindVertexArray(0);
  }
  // The control cage's edges: over any surface, or as the own edges of the cage alone
  // (lying on its faces, which are pushed back by the fill's polygon offset).
  if (over || (alone && !subdivided_)) {
    useThickLineShader(thick_, view, projection, width, height);
    edges_.draw(thick_, std::max(1.5f, h / 500.0f), (over ? 0.15f : 0.01f) * meanEdge_);
  }
  if (options.cageIrregular && (over || alone))
    irregular_.draw(points_, view, projection, std::clamp(h / 70.0f, 6.0f, 14.0f), 0.5f * meanEdge_);
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace quadcage::viewer
