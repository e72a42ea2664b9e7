#pragma once
// What the review page shows, made from core's results: renders of the input, the cage
// and its Catmull-Clark limit surface from four azimuths (render/SoftwareRenderer.h,
// one framing for all, so the rows line up), every baked map as its atlas and on the
// cage, the quad-mesh quality table and the valence / angle-deviation / scaled-Jacobian
// histograms. reportHtml() turns it into the page.
#include <string>
#include <vector>

#include "bake/MapBaker.h"
#include "mesh/MeshTypes.h"
#include "quality/QuadMeshQuality.h"
#include "report/HtmlReport.h"

namespace quadcage {

struct ReviewReportOptions {
  std::string title = "quadcage review";
  std::string subtitle;
  std::vector<ReportRow> summary;  // put first in the summary table (input file, settings, times)
  std::vector<std::string> warnings;
  int viewSize = 400;               // pixels of each render (square)
  int supersample = 2;
  std::vector<double> azimuths{0, 90, 180, 270};
  double elevationDegrees = 20;
  int limitLevels = 0;              // 0: 3 for cages up to 4000 faces, else 2
  int maxEdgeFaces = 3000;          // the input's edges are drawn up to this many triangles
  int atlasPreview = 512;           // the atlas is shown box-filtered down to at most this size
  std::vector<double> mapAzimuths{0, 180};
};

struct ReviewReport {
  ReportPage page;
  double secondsRender = 0, secondsEncode = 0;
  int images = 0;
};

// `baked` may be null (no maps section). Throws what the renderer, OpenSubdiv and the
// PNG encoder throw.
ReviewReport makeReviewReport(const TriMesh& input, const PolyMesh& cage, const QuadMeshQuality& quality,
                              const BakeResult* baked, const ReviewReportOptions& options = {});

// The quality table rows (also used by the tests): name, value, what good looks like.
std::vector<ReportRow> qualityRows(const QuadMeshQuality& quality);
// Valence (interior and boundary: sums to the cage's vertices), angle deviation per
// quad corner (sums to 4 x quads) and scaled Jacobian per quad (sums to the quads).
std::vector<std::string> qualityHistograms(const QuadMeshQuality& quality);

}  // namespace quadcage
