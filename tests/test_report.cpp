// The review report (core/render, core/report, quadcage report): the CPU renderer's
// silhouette, depth order and determinism, base64, SVG histograms that sum to what
// they count, the per-element quality values behind them, and the CLI end to end: the
// page's sections and numbers, only data: URIs, decodable PNGs, clean failures, and
// (when Debian's chromium is installed) that a headless browser loads it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <regex>
#include <set>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "bake/ImageFiles.h"
#include "quality/QuadMeshQuality.h"
#include "render/SoftwareRenderer.h"
#include "report/Base64.h"
#include "report/ReviewReport.h"
#include "report/SvgCharts.h"

using namespace quadcage;
using namespace quadcage::test;
namespace fs = std::filesystem;

namespace {

// Axis-aligned cube of side `side` centred at c, 6 quads, outward.
void addCube(PolyMesh& mesh, const Vec3& c, double side) {
  std::vector<PolyMesh::VertexHandle> v;
  for (int k = 0; k < 8; ++k)
    v.push_back(mesh.add_vertex(c + 0.5 * side * Vec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1)));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) mesh.add_face({v[f[0]], v[f[1]], v[f[2]], v[f[3]]});
}

RenderOptions frontView(int size) {
  RenderOptions o;
  o.width = o.height = size;
  o.supersample = 1;
  o.elevationDegrees = 0;
  o.azimuthDegrees = 0;
  o.center = Vec3(0, 0, 0);
  o.radius = 1;
  o.margin = 1;
  o.drawEdges = false;
  return o;
}

std::string quote(const std::string& s) { return "'" + s + "'"; }
int reportCli(const std::string& args, std::string* output = nullptr) {
  return runCommand(quote(cliPath()) + " report " + args + " 2>&1", output);
}

// Every value of an attribute (src="..." or href="...", any case) in the page; a plain
// scan, since std::regex recurses per character and overflows the stack on a
// megabyte-long data: URI.
std::vector<std::string> attributeValues(const std::string& html, const std::string& name) {
  std::string lower = html;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::vector<std::string> values;
  for (size_t at = lower.find(name); at != std::string::npos; at = lower.find(name, at + 1)) {
    if (at == 0 || !std::isspace(static_cast<unsigned char>(lower[at - 1]))) continue;
    size_t k = at + name.size();
    while (k < lower.size() && std::isspace(static_cast<unsigned char>(lower[k]))) ++k;
    if (k >= lower.size() || lower[k] != '=') continue;
    ++k;
    while (k < lower.size() && std::isspace(static_cast<unsigned char>(lower[k]))) ++k;
    const char q = k < lower.size() ? lower[k] : 0;
    if (q != '"' && q != '\'') {
      values.push_back(html.substr(k, lower.find_first_of(" >", k) - k));  // unquoted
      continue;
    }
    values.push_back(html.substr(k + 1, lower.find(q, k + 1) - k - 1));
  }
  return values;
}

// The <svg class="histogram"> with this data-title: its data-total and the sum of its bars.
std::pair<long, long> histogramTotals(const std::string& html, const std::string& title) {
  const size_t at = html.find("data-title=\"" + title + "\"");
  if (at == std::string::npos) return {-1, -1};
  const size_t start = html.rfind("<svg", at), end = html.find("</svg>", at);
  const std::string svg = html.substr(start, end - start);
  std::smatch m;
  long total = -1, sum = 0;
  if (std::regex_search(svg, m, std::regex("data-total=\"(\\d+)\""))) total = std::stol(m[1].str());
  const std::regex bar("data-count=\"(\\d+)\"");
  for (std::sregex_iterator it(svg.begin(), svg.end(), bar), e; it != e; ++it) sum += std::stol((*it)[1].str());
  return {total, sum};
}

// The value cell of a quality-table row.
std::string tableValue(const std::string& html, const std::string& name) {
  const std::string key = "<td>" + name + "</td><td class=\"value\">";
  const size_t at = html.find(key);
  if (at == std::string::npos) return "";
  const size_t start = at + key.size();
  return html.substr(start, html.find("</td>", start) - start);
}

}  // namespace

TEST(Renderer, CubeSilhouetteCoversItsProjectedSquare) {
  PolyMesh cube;
  addCube(cube, Vec3(0, 0, 0), 1.0);
  // 200 px across a radius-1 view: 100 px per unit, the front face spans x, y in [50, 150).
  const RenderedImage image = renderMesh(cube, frontView(200));
  ASSERT_EQ(image.rgb.size(), 3u * 200 * 200);
  double covered = 0;
  int outside = 0, missing = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      const float c = image.coverage[static_cast<size_t>(y) * 200 + static_cast<size_t>(x)];
      covered += c;
      const bool inside = x >= 50 && x < 150 && y >= 50 && y < 150;
      if (!inside && c > 0) ++outside;
      if (inside && c == 0) ++missing;
    }
  EXPECT_NEAR(covered, 100.0 * 100.0, 1.0);
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(missing, 0);
  // Background exactly where there is no mesh; depth of the front face z = 0.5.
  const size_t corner = 0, centre = 100 * 200 + 100;
  for (int c = 0; c < 3; ++c) EXPECT_EQ(image.rgb[corner * 3 + static_cast<size_t>(c)], 255);
  EXPECT_TRUE(std::isnan(image.depth[corner]));
  EXPECT_NEAR(image.depth[centre], 0.5, 1e-6);
  EXPECT_EQ(image.face[centre], 1) << "the +z face";
  // The face square to a head light slightly off the view direction is lit, not black.
  EXPECT_GT(image.rgb[centre * 3], 150);
}

TEST(Renderer, NearerSurfaceWinsWhateverTheFaceOrderAndRendersAreDeterministic) {
  for (bool nearFirst : {true, false}) {
    PolyMesh mesh;
    // Near cube (z = 1, shifted right) and far cube (z = 0), overlapping on screen.
    if (nearFirst) addCube(mesh, Vec3(0.4, 0, 1), 1.0);
    addCube(mesh, Vec3(0, 0, 0), 1.0);
    if (!nearFirst) addCube(mesh, Vec3(0.4, 0, 1), 1.0);
    const int nearFaces = nearFirst ? 0 : 6;
    RenderOptions o = frontView(200);
    o.radius = 2;  // 50 px per unit
    o.ambient = 1;  // unshaded: the albedo as is
    o.faceColor = [&](int face, double, double) -> std::array<uint8_t, 3> {
      return face >= nearFaces && face < nearFaces + 6 ? std::array<uint8_t, 3>{255, 0, 0} : std::array<uint8_t, 3>{0, 0, 255};
    };
    const RenderedImage image = renderMesh(mesh, o);
    // Overlap x in [-0.1, 0.5] -> pixels [95, 125); far cube alone x in [-0.5, -0.1) -> [75, 95).
    const size_t overlap = 100 * 200 + 110, farOnly = 100 * 200 + 85;
    EXPECT_EQ(image.rgb[overlap * 3], 255) << "near cube in front (near first: " << nearFirst << ")";
    EXPECT_EQ(image.rgb[overlap * 3 + 2], 0);
    EXPECT_NEAR(image.depth[overlap], 1.5, 1e-6);
    EXPECT_EQ(image.rgb[farOnly * 3 + 2], 255);
    EXPECT_NEAR(image.depth[farOnly], 0.5, 1e-6);
    EXPECT_EQ(renderMesh(mesh, o).rgb, image.rgb) << "deterministic";
  }
}

TEST(Renderer, EdgesAreDrawnOnVisibleFacesOnly) {
  PolyMesh cube;
  addCube(cube, Vec3(0, 0, 0), 1.0);
  RenderOptions o = frontView(200);
  o.drawEdges = true;
  o.azimuthDegrees = 30;
  o.elevationDegrees = 25;
  const RenderedImage image = renderMesh(cube, o);
  int edgePixels = 0, edgeOffMesh = 0;
  for (size_t p = 0; p < image.coverage.size(); ++p) {
    const bool edge = image.rgb[3 * p] == o.edge[0] && image.rgb[3 * p + 1] == o.edge[1] && image.rgb[3 * p + 2] == o.edge[2];
    edgePixels += edge;
    edgeOffMesh += edge && image.coverage[p] == 0;
  }
  EXPECT_GT(edgePixels, 9 * 40) << "the 9 visible edges of a cube seen from a corner";
  EXPECT_EQ(edgeOffMesh, 0);
  // The hidden corner (-x, -y, -z) projects inside the silhouette: no edge meets there.
  RenderOptions probe = o;
  probe.drawEdges = false;
  const RenderedImage plain = renderMesh(cube, probe);
  int differ = 0;
  for (size_t p = 0; p < image.coverage.size(); ++p) differ += image.rgb[3 * p] != plain.rgb[3 * p];
  EXPECT_LT(differ, 9 * 200 * 2) << "no more than the visible edges are drawn";
}

TEST(ReportParts, Base64RoundTripsAndMatchesTheRfcVectors) {
  EXPECT_EQ(base64Encode(""), "");
  EXPECT_EQ(base64Encode("f"), "Zg==");
  EXPECT_EQ(base64Encode("fo"), "Zm8=");
  EXPECT_EQ(base64Encode("foo"), "Zm9v");
  EXPECT_EQ(base64Encode("foobar"), "Zm9vYmFy");
  std::string bytes;
  for (int i = 0; i < 1000; ++i) bytes += static_cast<char>((i * 37) & 255);
  EXPECT_EQ(base64Decode(base64Encode(bytes)), bytes);
  EXPECT_THROW(base64Decode("abc"), std::invalid_argument);
  EXPECT_THROW(base64Decode("ab!d"), std::invalid_argument);
}

TEST(ReportParts, HistogramBarsSumToTheValuesCounted) {
  const std::vector<double> values = {-5, 0, 0.05, 0.1, 0.95, 1, 7, std::nan("")};
  Histogram h = histogramOfValues(values, 0, 1, 10);
  ASSERT_EQ(h.counts.size(), 11u) << "10 bins and a NaN bar";
  EXPECT_EQ(h.total(), 8);
  EXPECT_EQ(h.counts[0], 3) << "-5 (clamped), 0, 0.05";
  EXPECT_EQ(h.counts[1], 1);
  EXPECT_EQ(h.counts[9], 3) << "0.95, 1 and 7 (clamped)";
  EXPECT_EQ(h.labels.back(), "NaN");
  const std::string svg = "<x>" + histogramSvg(h, SvgChartOptions{"T", "x", 400, 200, "#000", {}});
  EXPECT_EQ(histogramTotals(svg, "T"), std::make_pair(8L, 8L));
  Histogram c = histogramOfCounts({{3, 4}, {4, 10}, {5, 2}});
  EXPECT_EQ(c.labels, (std::vector<std::string>{"3", "4", "5"}));
  EXPECT_EQ(c.total(), 16);
}

TEST(ReportParts, ElementValuesAreTheOnesBehindTheQualityNumbers) {
  TriMesh torus = makeTorus(2, 0.7, 24, 12);
  PolyMesh quads;
  for (auto v : torus.vertices()) quads.add_vertex(torus.point(v));
  // Re-pair the torus's triangles into its 24 x 12 quads (the pairs share a diagonal).
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 12; ++j) {
      auto id = [&](int a, int b) { return quads.vertex_handle(static_cast<unsigned>(((a + 24) % 24) * 12 + (b + 12) % 12)); };
      quads.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  QuadMeshQualityOptions qo;
  qo.measureDistance = false;
  const QuadMeshQuality q = measureQuadMeshQuality(quads, nullptr, qo);
  ASSERT_EQ(q.topology.faces, 24 * 12);
  ASSERT_EQ(q.cornerAngleDeviations.size(), 4u * 24 * 12);
  ASSERT_EQ(q.quadScaledJacobians.size(), 24u * 12);
  double sum = 0;
  for (double d : q.cornerAngleDeviations) sum += d;
  EXPECT_NEAR(sum / static_cast<double>(q.cornerAngleDeviations.size()), q.angleDeviationMean, 1e-12);
  EXPECT_DOUBLE_EQ(*std::min_element(q.quadScaledJacobians.begin(), q.quadScaledJacobians.end()), q.scaledJacobianMin);
  const std::vector<std::string> svgs = qualityHistograms(q);
  ASSERT_EQ(svgs.size(), 3u);
  std::string all;
  for (const auto& s : svgs) all += s;
  EXPECT_EQ(histogramTotals(all, "Vertex valence"), std::make_pair(long{q.topology.vertices}, long{q.topology.vertices}));
  EXPECT_EQ(histogramTotals(all, "Corner angle deviation"), std::make_pair(4L * 24 * 12, 4L * 24 * 12));
  EXPECT_EQ(histogramTotals(all, "Scaled Jacobian"), std::make_pair(24L * 12, 24L * 12));
}

TEST(CliReport, TorusPageIsSelfContainedWithEverySectionAndConsistentNumbers) {
  const std::string dir = scratchDir("CliReport"), page = dir + "/torus.html";
  std::string text;
  ASSERT_EQ(reportCli(quote(samplePath("torus.obj")) + " --faces 300 --size 256 --view-size 128 -o " + quote(page), &text), 0)
      << text;
  EXPECT_NE(text.find("render"), std::string::npos) << "per-stage progress on stderr";
  ASSERT_TRUE(fileExists(page));
  const std::string html = readFile(page);
  for (const char* id : {"summary", "renders", "maps", "quality", "histograms"})
    EXPECT_NE(html.find(std::string("<section id=\"") + id + "\""), std::string::npos) << id;
  for (const char* title : {"Input", "Cage", "Limit surface"}) EXPECT_NE(html.find(std::string("<h3>") + title + "</h3>"), std::string::npos);
  for (const char* map : {"dirichlet", "conformal", "area", "flip", "deviation"})
    EXPECT_NE(html.find(std::string("id=\"map-") + map + "\""), std::string::npos) << map;

  // Only embedded data: 4 views x 3 surfaces + per map the atlas and 2 views.
  const std::vector<std::string> src = attributeValues(html, "src"), href = attributeValues(html, "href");
  EXPECT_EQ(src.size(), 12u + 5u * 3u);
  EXPECT_TRUE(href.empty());
  EXPECT_EQ(html.find("url(http"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  int decoded = 0;
  for (const std::string& uri : src) {
    ASSERT_EQ(uri.rfind("data:image/png;base64,", 0), 0u) << uri.substr(0, 60);
    const std::string png = base64Decode(uri.substr(std::strlen("data:image/png;base64,")));
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    if (decoded++ < 2) {  // the first renders read back at the requested size
      writeFile(dir + "/probe.png", png);
      const FloatImage image = readImage(dir + "/probe.png");
      EXPECT_EQ(image.width, 128);
    }
  }

  // The histograms count what the quality table reports.
  const int faces = std::stoi(tableValue(html, "faces")), vertices = std::stoi(tableValue(html, "vertices"));
  EXPECT_NEAR(faces, 300, 60);
  EXPECT_EQ(tableValue(html, "non-quad faces"), "0");
  EXPECT_EQ(tableValue(html, "genus"), "1");
  EXPECT_EQ(histogramTotals(html, "Vertex valence"), std::make_pair(long{vertices}, long{vertices}));
  EXPECT_EQ(histogramTotals(html, "Corner angle deviation"), std::make_pair(4L * faces, 4L * faces));
  EXPECT_EQ(histogramTotals(html, "Scaled Jacobian"), std::make_pair(long{faces}, long{faces}));
  // The legend of each map carries its range.
  EXPECT_NE(html.find("class=\"legend\""), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temporary left: " << e.path();
}

TEST(CliReport, BadInputFailsCleanlyAndKeepsExistingFiles) {
  const std::string dir = scratchDir("CliReportBad"), bad = dir + "/bad.obj", out = dir + "/out.html";
  std::string text;
  writeFile(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 9\n");
  EXPECT_EQ(reportCli(quote(bad) + " -o " + quote(out), &text), 1);
  EXPECT_NE(text.find(bad), std::string::npos) << text;
  EXPECT_FALSE(fileExists(out));
  writeFile(out, "precious");
  EXPECT_EQ(reportCli(quote(dir + "/missing.obj") + " -o " + quote(out), &text), 1);
  EXPECT_EQ(readFile(out), "precious");
  EXPECT_EQ(reportCli(quote(samplePath("torus.obj")) + " -o " + quote(dir + "/report.txt"), &text), 2) << text;
  EXPECT_NE(text.find("report.txt"), std::string::npos) << text;
  EXPECT_EQ(reportCli(quote(samplePath("torus.obj")) + " -o " + quote(dir + "/no/such/r.html"), &text), 2) << text;
  EXPECT_EQ(reportCli(quote(samplePath("torus.obj")) + " --maps bogus -o " + quote(out), &text), 2) << text;
  EXPECT_EQ(reportCli(quote(samplePath("torus.obj")), &text), 2) << "missing -o is a usage error";
  EXPECT_EQ(readFile(out), "precious");
  EXPECT_FALSE(fileExists(dir + "/report.txt"));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temporary left: " << e.path();
  EXPECT_EQ(reportCli("--help", &text), 0);
  EXPECT_NE(text.find("session"), std::string::npos) << "--help says sessions are not accepted yet";
}

// scripts/setup.sh installs Debian's chromium; without it this test says so and skips.
TEST(CliReport, OpensInHeadlessChromiumWithoutErrors) {
  if (runCommand("command -v chromium >/dev/null 2>&1") != 0) GTEST_SKIP() << "chromium not installed (scripts/setup.sh)";
  const std::string dir = scratchDir("CliReportChromium"), page = dir + "/kitten.html", shot = dir + "/kitten.png";
  std::string text;
  ASSERT_EQ(reportCli(quote(samplePath("kitten.obj")) + " --faces 400 --size 256 --view-size 160 -q -o " + quote(page), &text), 0)
      << text;
  // --enable-logging=stderr prints the page's console messages and failed loads.
  const std::string chromium = "timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
                               "--no-first-run --enable-logging=stderr --v=0 --user-data-dir=" +
                               quote(dir + "/profile") + " ";
  ASSERT_EQ(runCommand(chromium + "--window-size=1200,3000 --screenshot=" + quote(shot) + " " + quote("file://" + page) + " 2>&1", &text), 0)
      << text;
  for (const char* error : {"Failed to load resource", "Uncaught", "Not allowed to load", "net::ERR_", "CONSOLE"})
    EXPECT_EQ(text.find(error), std::string::npos) << error << " in:\n" << text;
  ASSERT_TRUE(fileExists(shot));
  const FloatImage image = readImage(shot);
  ASSERT_EQ(image.width, 1200);
  ASSERT_EQ(image.height, 3000);
  // Not a blank page: the renders (grey and beige surfaces) show.
  std::set<int> colours;
  for (int y = 0; y < image.height; y += 7)
    for (int x = 0; x < image.width; x += 7)
      colours.insert(static_cast<int>(image.at(x, y, 0) * 15) * 256 + static_cast<int>(image.at(x, y, 1) * 15) * 16 +
                     static_cast<int>(image.at(x, y, 2) * 15));
  EXPECT_GT(colours.size(), 40u);
  // Every image decodes: a copy of the page with a probe script (the page itself has
  // none) that marks the body with the count of images the browser could not decode.
  const std::string probe = dir + "/probe.html";
  writeFile(probe, readFile(page) +
                       "<script>window.addEventListener('load', function () { var bad = 0; for (var i of "
                       "document.images) if (!i.complete || i.naturalWidth === 0) ++bad; "
                       "document.body.setAttribute('data-images', document.images.length); "
                       "document.body.setAttribute('data-broken', bad); });</script>\n");
  ASSERT_EQ(runCommand(chromium + "--dump-dom " + quote("file://" + probe) + " 2>/dev/null", &text), 0);
  EXPECT_NE(text.find("<body data-images=\"27\" data-broken=\"0\">"), std::string::npos)
      << text.substr(0, std::min<size_t>(text.size(), 2000));
}
