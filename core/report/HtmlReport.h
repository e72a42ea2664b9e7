#pragma once
// The review page as one self-contained HTML file: every image a data: URI (base64
// PNG), every chart inline SVG, the style inline; no script, no external reference, so
// it opens the same from a mail attachment, a file share or a browser without network.
#include <string>
#include <vector>

namespace quadcage {

struct ReportImage {
  std::string caption;
  std::string png;  // the PNG file's bytes
};

struct ReportRow {
  std::string name, value, note;
  bool warn = false;  // highlighted: the value is outside what a good cage has
};

// A row of pictures under a heading (the four views of one surface, say).
struct ReportFigureRow {
  std::string title, note;
  std::vector<ReportImage> images;
};

struct ReportMapSection {
  std::string name, description;
  std::string legendSvg;
  std::vector<ReportRow> statistics;
  std::vector<ReportImage> images;  // the atlas, then the map on the cage
};

struct ReportPage {
  std::string title, subtitle;
  std::vector<ReportRow> summary;
  std::vector<std::string> warnings;
  std::vector<ReportFigureRow> renders;
  std::vector<ReportMapSection> maps;
  std::vector<ReportRow> quality;
  std::vector<std::string> histograms;  // inline <svg> elements
};

std::string htmlEscape(const std::string& text);
std::string pngDataUri(const std::string& png);
// Sections (ids): summary, renders, maps, quality, histograms; empty ones say so.
std::string reportHtml(const ReportPage& page);

}  // namespace quadcage
