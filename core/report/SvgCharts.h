#pragma once
// Inline SVG for the HTML report: bar histograms and colour-map legends. Every bar is a
// <rect class="bar" data-label=".." data-count="N">, the <svg> carries data-total, so
// a script (or a test) reads the numbers back from the page.
#include <map>
#include <string>
#include <vector>

#include "bake/ColorMap.h"

namespace quadcage {

struct Histogram {
  std::vector<std::string> labels;  // one per bar
  std::vector<long> counts;
  long total() const;
};

// One bar per key, in key order, labelled "<key><suffix>".
Histogram histogramOfCounts(const std::map<int, int>& counts, const std::string& suffix = "");
// `bins` equal bins over [lo, hi]; values outside are counted in the end bins, NaN in a
// last "NaN" bar (only when there is one), so the bars sum to values.size().
Histogram histogramOfValues(const std::vector<double>& values, double lo, double hi, int bins, int decimals = 1);

struct SvgChartOptions {
  std::string title, xLabel;
  int width = 440, height = 230;
  std::string color = "#4c72b0";
  std::vector<std::string> barColors;  // per bar (overrides color where not empty)
};

std::string histogramSvg(const Histogram& histogram, const SvgChartOptions& options);
// A horizontal colour bar from lo to hi with tick labels.
std::string colorLegendSvg(ColorMap map, double lo, double hi, const std::string& title, int width = 440);

}  // namespace quadcage
