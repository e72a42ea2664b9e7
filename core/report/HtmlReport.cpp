#include "report/HtmlReport.h"

#include <sstream>

#include "report/Base64.h"

namespace quadcage {

namespace {

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 24px; color: #222; background: #fafafa; }
h1 { margin-bottom: 4px; } h2 { margin-top: 32px; border-bottom: 1px solid #ccc; }
.subtitle { color: #666; margin-top: 0; }
table { border-collapse: collapse; margin: 8px 0; }
td, th { border: 1px solid #ddd; padding: 4px 10px; text-align: left; vertical-align: top; }
th { background: #eee; } td.value { font-family: monospace; text-align: right; }
tr.warn td { background: #fde2e1; }
/* Four views side by side at any page width (they shrink rather than wrap). */
.row { display: grid; grid-template-columns: repeat(4, minmax(0, 300px)); gap: 10px; }
.charts { display: flex; flex-wrap: wrap; gap: 10px; }
figure { margin: 0; background: #fff; border: 1px solid #ddd; padding: 4px; }
figure img { display: block; width: 100%; height: auto; }
figcaption { font-size: 12px; color: #555; text-align: center; }
.warnings li { color: #a00; }
.map { margin-bottom: 18px; } .note { color: #666; font-size: 13px; }
svg { background: #fff; border: 1px solid #ddd; margin: 4px; }
)";

void table(std::ostringstream& s, const std::vector<ReportRow>& rows, bool notes) {
  s << "<table>\n<tr><th>measure</th><th>value</th>" << (notes ? "<th>note</th>" : "") << "</tr>\n";
  for (const ReportRow& r : rows) {
    s << "<tr" << (r.warn ? " class=\"warn\"" : "") << "><td>" << htmlEscape(r.name) << "</td><td class=\"value\">"
      << htmlEscape(r.value) << "</td>";
    if (notes) s << "<td>" << htmlEscape(r.note) << "</td>";
    s << "</tr>\n";
  }
  s << "</table>\n";
}

void figures(std::ostringstream& s, const std::vector<ReportImage>& images) {
  s << "<div class=\"row\">\n";
  for (const ReportImage& image : images)
    s << "<figure><img alt=\"" << htmlEscape(image.caption) << "\" src=\"" << pngDataUri(image.png)
      << "\"><figcaption>" << htmlEscape(image.caption) << "</figcaption></figure>\n";
  s << "</div>\n";
}

}  // namespace

std::string htmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string pngDataUri(const std::string& png) { return "data:image/png;base64," + base64Encode(png); }

std::string reportHtml(const ReportPage& page) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << htmlEscape(page.title)
    << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  s << "<h1>" << htmlEscape(page.title) << "</h1>\n<p class=\"subtitle\">" << htmlEscape(page.subtitle) << "</p>\n";

  s << "<section id=\"summary\">\n<h2>Summary</h2>\n";
  table(s, page.summary, false);
  if (!page.warnings.empty()) {
    s << "<ul class=\"warnings\">\n";
    for (const auto& w : page.warnings) s << "<li>" << htmlEscape(w) << "</li>\n";
    s << "</ul>\n";
  }
  s << "</section>\n";

  s << "<section id=\"renders\">\n<h2>Input, cage and limit surface</h2>\n";
  if (page.renders.empty()) s << "<p>No renders.</p>\n";
  for (const ReportFigureRow& row : page.renders) {
    s << "<h3>" << htmlEscape(row.title) << "</h3>\n";
    if (!row.note.empty()) s << "<p class=\"note\">" << htmlEscape(row.note) << "</p>\n";
    figures(s, row.images);
  }
  s << "</section>\n";

  s << "<section id=\"maps\">\n<h2>Baked maps</h2>\n";
  if (page.maps.empty()) s << "<p>No maps baked.</p>\n";
  for (const ReportMapSection& map : page.maps) {
    s << "<div class=\"map\" id=\"map-" << htmlEscape(map.name) << "\">\n<h3>" << htmlEscape(map.name) << "</h3>\n<p class=\"note\">"
      << htmlEscape(map.description) << "</p>\n"
      << map.legendSvg;
    table(s, map.statistics, false);
    figures(s, map.images);
    s << "</div>\n";
  }
  s << "</section>\n";

  s << "<section id=\"quality\">\n<h2>Quality report</h2>\n";
  table(s, page.quality, true);
  s << "</section>\n";

  s << "<section id=\"histograms\">\n<h2>Histograms</h2>\n<div class=\"charts\">\n";
  for (const auto& svg : page.histograms) s << svg;
  s << "</div>\n</section>\n</body>\n</html>\n";
  return s.str();
}

}  // namespace quadcage
