#include "report/ReviewReport.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "bake/BakeOutput.h"
#include "bake/ColorMap.h"
#include "bake/ImageFiles.h"
#include "render/SoftwareRenderer.h"
#include "report/SvgCharts.h"
#include "subdiv/Subdivision.h"

namespace quadcage {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string fmt(double v, const char* format = "%.4g") {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string azimuthName(double azimuth) {
  const int a = static_cast<int>(std::lround(std::fmod(std::fmod(azimuth, 360.0) + 360.0, 360.0)));
  switch (a) {
    case 0: return "front (+Z)";
    case 90: return "right (+X)";
    case 180: return "back (-Z)";
    case 270: return "left (-X)";
    default: return "azimuth " + std::to_string(a) + "°";
  }
}

ColorMap colorMapNamed(const std::string& name) {
  return name == "viridis" ? ColorMap::Viridis : name == "coolwarm" ? ColorMap::CoolWarm : ColorMap::Mask;
}

// Box filter by an integer factor so the preview is at most `limit` texels wide.
std::pair<int, std::vector<uint8_t>> shrink(const std::vector<uint8_t>& rgb, int width, int height, int limit, int* outHeight) {
  const int factor = std::max(1, (std::max(width, height) + limit - 1) / limit);
  const int w = width / factor, h = height / factor;
  std::vector<uint8_t> out(static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < factor; ++dy)
          for (int dx = 0; dx < factor; ++dx)
            sum += rgb[(static_cast<size_t>(y * factor + dy) * static_cast<size_t>(width) + static_cast<size_t>(x * factor + dx)) * 3 +
                       static_cast<size_t>(c)];
        out[(static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)) * 3 + static_cast<size_t>(c)] =
            static_cast<uint8_t>((sum + factor * factor / 2) / (factor * factor));
      }
  *outHeight = h;
  return {w, out};
}

SvgChartOptions chart(const std::string& title, const std::string& xLabel) {
  SvgChartOptions o;
  o.title = title;
  o.xLabel = xLabel;
  return o;
}

}  // namespace

std::vector<ReportRow> qualityRows(const QuadMeshQuality& q) {
  const auto& t = q.topology;
  std::vector<ReportRow> rows = {
      {"faces", std::to_string(t.faces), "", false},
      {"vertices", std::to_string(t.vertices), "", false},
      {"non-quad faces", std::to_string(q.nonQuads), "0 for a pure-quad cage", q.nonQuads > 0},
      {"manifold", t.manifold ? "yes" : "no", "yes", !t.manifold},
      {"genus", std::to_string(t.genus), "input: " + std::to_string(q.referenceTopology.genus),
       q.hasDistance && t.genus != q.referenceTopology.genus},
      {"boundary loops", std::to_string(t.boundaryLoops), "input: " + std::to_string(q.referenceTopology.boundaryLoops),
       q.hasDistance && t.boundaryLoops != q.referenceTopology.boundaryLoops},
      {"irregular vertices (interior valence != 4)", std::to_string(q.irregularVertices), "", false},
      {"irregular boundary vertices (valence != 3)", std::to_string(q.irregularBoundaryVertices), "", false},
      {"angle deviation mean", fmt(q.angleDeviationMean, "%.2f°"), "|corner angle - 90°|", q.angleDeviationMean > 20},
      {"angle deviation p95", fmt(q.angleDeviationP95, "%.2f°"), "", false},
      {"angle deviation max", fmt(q.angleDeviationMax, "%.2f°"), "", false},
      {"near-degenerate quads", std::to_string(q.nearDegenerateQuads), "a corner below 10° or above 170°",
       q.nearDegenerateQuads > 0},
      {"scaled Jacobian min", fmt(q.scaledJacobianMin, "%.3f"), "1 rectangle, <= 0 folded", q.scaledJacobianMin <= 0},
      {"scaled Jacobian mean", fmt(q.scaledJacobianMean, "%.3f"), "", false},
      {"edge length relative std", fmt(q.edgeLengthRelativeStd, "%.3f"), "edge lengths / their mean", false},
      {"edge length min / max ratio", fmt(q.edgeLengthMinRatio, "%.3f") + " / " + fmt(q.edgeLengthMaxRatio, "%.3f"), "", false}};
  if (q.hasDistance) {
    rows.push_back({"Hausdorff distance to the input", fmt(q.hausdorff, "%.3e"), "of the input's bounding-box diagonal (" +
                                                                                     fmt(q.referenceBboxDiagonal) + ")",
                    false});
    rows.push_back({"RMS distance to the input", fmt(q.rms, "%.3e"), "of the diagonal", false});
  }
  return rows;
}

std::vector<std::string> qualityHistograms(const QuadMeshQuality& q) {
  Histogram valence = histogramOfCounts(q.valenceHistogramInterior);
  SvgChartOptions vo = chart("Vertex valence", "edges at a vertex (b: boundary)");
  for (size_t i = 0; i < valence.labels.size(); ++i) vo.barColors.push_back(valence.labels[i] == "4" ? "#55a868" : "#c44e52");
  Histogram boundary = histogramOfCounts(q.valenceHistogramBoundary, "b");
  for (size_t i = 0; i < boundary.labels.size(); ++i) {
    valence.labels.push_back(boundary.labels[i]);
    valence.counts.push_back(boundary.counts[i]);
    vo.barColors.push_back(boundary.labels[i] == "3b" ? "#8fbf9a" : "#dd8452");
  }
  std::vector<std::string> svgs;
  svgs.push_back(histogramSvg(valence, vo));
  svgs.push_back(histogramSvg(histogramOfValues(q.cornerAngleDeviations, 0, 90, 18, 0),
                              chart("Corner angle deviation", "|angle - 90| in degrees, per quad corner")));
  svgs.push_back(histogramSvg(histogramOfValues(q.quadScaledJacobians, -1, 1, 20, 1),
                              chart("Scaled Jacobian", "smallest corner value per quad")));
  return svgs;
}

ReviewReport makeReviewReport(const TriMesh& input, const PolyMesh& cage, const QuadMeshQuality& quality,
                              const BakeResult* baked, const ReviewReportOptions& o) {
  ReviewReport out;
  ReportPage& page = out.page;
  page.title = o.title;
  page.subtitle = o.subtitle;
  page.summary = o.summary;
  page.warnings = o.warnings;
  double render = 0, encode = 0;
  auto png = [&](const RenderedImage& image, const std::string& caption) {
    auto t = Clock::now();
    ReportImage r{caption, encodePngRgb8(image.width, image.height, image.rgb)};
    encode += since(t);
    ++out.images;
    return r;
  };

  // One framing for every render: the input's bounding sphere.
  PolyMesh inputPoly;
  for (auto v : input.vertices()) inputPoly.add_vertex(input.point(v));
  {
    std::vector<PolyMesh::VertexHandle> c;
    for (auto f : input.faces()) {
      c.clear();
      for (auto v : f.vertices()) c.push_back(inputPoly.vertex_handle(static_cast<unsigned>(v.idx())));
      inputPoly.add_face(c);
    }
  }
  RenderOptions base;
  base.width = base.height = o.viewSize;
  base.supersample = o.supersample;
  base.elevationDegrees = o.elevationDegrees;
  base.center = boundingSphere(inputPoly).first;
  std::vector<double> azimuths = o.azimuths;
  azimuths.insert(azimuths.end(), o.mapAzimuths.begin(), o.mapAzimuths.end());
  base.radius = framingRadius(inputPoly, base.center, azimuths, o.elevationDegrees);

  SubdivisionOptions so;
  so.levels = o.limitLevels > 0 ? o.limitLevels : cage.n_faces() <= 4000 ? 3 : 2;
  so.projectToLimit = true;
  auto t = Clock::now();
  PolyMesh limit = subdivide(cage, so).mesh;
  render += since(t);

  struct Surface {
    std::string title, note;
    const PolyMesh* mesh;
    bool edges;
    std::array<uint8_t, 3> color;
  };
  const bool inputEdges = static_cast<int>(input.n_faces()) <= o.maxEdgeFaces;
  const std::vector<Surface> surfaces = {
      {"Input", std::to_string(input.n_faces()) + " triangles" + (inputEdges ? "" : " (edges not drawn)"), &inputPoly,
       inputEdges, {196, 200, 206}},
      {"Cage", std::to_string(cage.n_faces()) + " faces, polygon edges drawn", &cage, true, {222, 206, 170}},
      {"Limit surface", "Catmull-Clark limit of the cage (OpenSubdiv, " + std::to_string(so.levels) +
                            " levels projected to the limit, " + std::to_string(limit.n_faces()) + " faces)",
       &limit, false, {176, 204, 222}}};
  for (const Surface& s : surfaces) {
    ReportFigureRow row{s.title, s.note, {}};
    for (double azimuth : o.azimuths) {
      RenderOptions ro = base;
      ro.azimuthDegrees = azimuth;
      ro.drawEdges = s.edges;
      ro.surface = s.color;
      t = Clock::now();
      RenderedImage image = renderMesh(*s.mesh, ro);
      render += since(t);
      row.images.push_back(png(image, s.title + ", " + azimuthName(azimuth)));
    }
    page.renders.push_back(std::move(row));
  }

  if (baked) {
    const TextureAtlas& a = baked->atlas;
    static const char* kDescriptions[][2] = {
        {"dirichlet", "Symmetric Dirichlet energy of the map's Jacobian relative to the grid scale (4 at an isometry)."},
        {"conformal", "Conformal distortion σ1/σ2 of the map (1: angles kept)."},
        {"area", "Area distortion σ1·σ2 of the map relative to the grid scale (1: target quad size)."},
        {"flip", "Flip mask: 1 where the input triangle is flipped or degenerate in the map."},
        {"deviation", "Signed distance from the cage's limit surface to the input, relative to the bounding-box "
                      "diagonal (red: limit outside the input, blue: inside)."}};
    for (const BakedChannel& c : baked->channels) {
      const ChannelLegend legend = channelLegend(*baked, c);
      std::vector<uint8_t> rgb = colorMapped(*baked, c, legend);
      ReportMapSection section;
      section.name = c.name;
      for (const auto& d : kDescriptions)
        if (c.name == d[0]) section.description = d[1];
      section.legendSvg = colorLegendSvg(colorMapNamed(legend.colormap), legend.lo, legend.hi,
                                         c.name + " (" + legend.colormap + ", values beyond the range clamped)");
      section.statistics = {{"min / mean / max", fmt(legend.min) + " / " + fmt(legend.mean) + " / " + fmt(legend.max), "", false},
                            {"p01 / p99", fmt(legend.p01) + " / " + fmt(legend.p99), "", false},
                            {"texels (finite / NaN)", std::to_string(legend.finite) + " / " + std::to_string(legend.nan), "", false}};
      int h = 0;
      auto [w, small] = shrink(rgb, a.width, a.height, o.atlasPreview, &h);
      t = Clock::now();
      section.images.push_back({"atlas " + std::to_string(a.width) + "×" + std::to_string(a.height) +
                                    (w != a.width ? " (shown at " + std::to_string(w) + "×" + std::to_string(h) + ")" : ""),
                                encodePngRgb8(w, h, small)});
      encode += since(t);
      ++out.images;
      for (double azimuth : o.mapAzimuths) {
        RenderOptions ro = base;
        ro.azimuthDegrees = azimuth;
        ro.drawEdges = false;
        ro.ambient = 0.55;  // keep the colours readable
        ro.faceColor = [&](int face, double s, double tt) -> std::array<uint8_t, 3> {
          const int x = a.tileX(face) + std::clamp(static_cast<int>(s * a.tileSize), 0, a.tileSize - 1);
          const int y = a.tileY(face) + std::clamp(static_cast<int>((1 - tt) * a.tileSize), 0, a.tileSize - 1);
          const size_t i = baked->texel(x, y);
          if (!baked->coverage[i]) return {90, 90, 90};
          return {rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]};
        };
        t = Clock::now();
        RenderedImage image = renderMesh(cage, ro);
        render += since(t);
        section.images.push_back(png(image, c.name + " on the cage, " + azimuthName(azimuth)));
      }
      page.maps.push_back(std::move(section));
    }
  }

  page.quality = qualityRows(quality);
  page.histograms = qualityHistograms(quality);
  out.secondsRender = render;
  out.secondsEncode = encode;
  return out;
}

}  // namespace quadcage
