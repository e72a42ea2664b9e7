#include "report/SvgCharts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace quadcage {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double v, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::string shortNumber(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

std::string hex(const std::array<uint8_t, 3>& c) {
  char text[16];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c[0], c[1], c[2]);
  return text;
}

}  // namespace

long Histogram::total() const {
  long t = 0;
  for (long c : counts) t += c;
  return t;
}

Histogram histogramOfCounts(const std::map<int, int>& counts, const std::string& suffix) {
  Histogram h;
  for (auto [key, n] : counts) {
    h.labels.push_back(std::to_string(key) + suffix);
    h.counts.push_back(n);
  }
  return h;
}

Histogram histogramOfValues(const std::vector<double>& values, double lo, double hi, int bins, int decimals) {
  Histogram h;
  bins = std::max(1, bins);
  const double width = (hi - lo) / bins;
  for (int b = 0; b < bins; ++b) h.labels.push_back(number(lo + b * width, decimals) + "–" + number(lo + (b + 1) * width, decimals));
  h.counts.assign(static_cast<size_t>(bins), 0);
  long nan = 0;
  for (double v : values) {
    if (!std::isfinite(v)) {
      ++nan;
      continue;
    }
    const int b = width > 0 ? static_cast<int>(std::floor((v - lo) / width)) : 0;
    ++h.counts[static_cast<size_t>(std::clamp(b, 0, bins - 1))];
  }
  if (nan > 0) {
    h.labels.push_back("NaN");
    h.counts.push_back(nan);
  }
  return h;
}

std::string histogramSvg(const Histogram& histogram, const SvgChartOptions& o) {
  const int left = 46, right = 10, top = 28, bottom = 46;
  const int plotW = o.width - left - right, plotH = o.height - top - bottom;
  const size_t n = histogram.counts.size();
  const long peak = n ? *std::max_element(histogram.counts.begin(), histogram.counts.end()) : 0;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"histogram\" width=\"" << o.width << "\" height=\"" << o.height
    << "\" viewBox=\"0 0 " << o.width << " " << o.height << "\" data-title=\"" << escape(o.title) << "\" data-total=\""
    << histogram.total() << "\" font-family=\"sans-serif\" font-size=\"10\">\n";
  s << "<text x=\"" << o.width / 2 << "\" y=\"16\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">"
    << escape(o.title) << "</text>\n";
  s << "<line x1=\"" << left << "\" y1=\"" << top + plotH << "\" x2=\"" << left + plotW << "\" y2=\"" << top + plotH
    << "\" stroke=\"#333\"/>\n";
  s << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\"" << top + plotH
    << "\" stroke=\"#333\"/>\n";
  s << "<text x=\"" << left - 4 << "\" y=\"" << top + 4 << "\" text-anchor=\"end\">" << peak << "</text>\n";
  s << "<text x=\"" << left - 4 << "\" y=\"" << top + plotH << "\" text-anchor=\"end\">0</text>\n";
  const double slot = n ? static_cast<double>(plotW) / static_cast<double>(n) : 0;
  // Label every k-th bar so the labels do not overlap.
  size_t longest = 1;
  for (const auto& label : histogram.labels) longest = std::max(longest, label.size());
  const double labelWidth = 6.0 * static_cast<double>(longest) + 6;  // ~6 px per character at font-size 10
  const size_t every = std::max<size_t>(1, static_cast<size_t>(std::ceil(labelWidth / std::max(1.0, slot))));
  for (size_t i = 0; i < n; ++i) {
    const long c = histogram.counts[i];
    const double hgt = peak > 0 ? plotH * static_cast<double>(c) / static_cast<double>(peak) : 0;
    const double x = left + slot * static_cast<double>(i) + 0.1 * slot;
    const std::string color = i < o.barColors.size() && !o.barColors[i].empty() ? o.barColors[i] : o.color;
    s << "<rect class=\"bar\" data-label=\"" << escape(histogram.labels[i]) << "\" data-count=\"" << c << "\" x=\""
      << number(x, 2) << "\" y=\"" << number(top + plotH - hgt, 2) << "\" width=\"" << number(0.8 * slot, 2)
      << "\" height=\"" << number(hgt, 2) << "\" fill=\"" << color << "\"><title>" << escape(histogram.labels[i]) << ": "
      << c << "</title></rect>\n";
    if (i % every == 0)
      s << "<text x=\"" << number(left + slot * (static_cast<double>(i) + 0.5), 2) << "\" y=\"" << top + plotH + 12
        << "\" text-anchor=\"middle\">" << escape(histogram.labels[i]) << "</text>\n";
  }
  s << "<text x=\"" << left + plotW / 2 << "\" y=\"" << o.height - 8 << "\" text-anchor=\"middle\">" << escape(o.xLabel)
    << " (total " << histogram.total() << ")</text>\n";
  s << "</svg>\n";
  return s.str();
}

std::string colorLegendSvg(ColorMap map, double lo, double hi, const std::string& title, int width) {
  const int height = 52, left = 10, barW = width - 2 * left;
  static int counter = 0;  // unique gradient ids within one page
  const std::string id = "legend" + std::to_string(counter++);
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"legend\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" data-lo=\"" << lo << "\" data-hi=\"" << hi
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n<defs><linearGradient id=\"" << id << "\">";
  const int stops = map == ColorMap::Mask ? 1 : 16;
  for (int k = 0; k <= stops; ++k) {
    const double x = static_cast<double>(k) / stops;
    s << "<stop offset=\"" << number(x, 4) << "\" stop-color=\"" << hex(colorOf(map, x)) << "\"/>";
  }
  s << "</linearGradient></defs>\n";
  s << "<text x=\"" << left << "\" y=\"12\">" << escape(title) << "</text>\n";
  s << "<rect x=\"" << left << "\" y=\"17\" width=\"" << barW << "\" height=\"14\" fill=\"url(#" << id
    << ")\" stroke=\"#555\"/>\n";
  for (int k = 0; k <= 4; ++k) {
    const double x = left + barW * k / 4.0;
    const char* anchor = k == 0 ? "start" : k == 4 ? "end" : "middle";
    s << "<text x=\"" << number(x, 1) << "\" y=\"45\" text-anchor=\"" << anchor << "\">"
      << shortNumber(lo + (hi - lo) * k / 4.0) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace quadcage
