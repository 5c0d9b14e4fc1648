#include "scooter/experiment/html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

namespace scooter::experiment {
namespace {

/// The inline style of every page: readable tables, pictures in a row, nothing fetched.
constexpr const char* kStyle = R"(
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 72em; padding: 0 1em;
       color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; } h2 { font-size: 1.3em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.1em; } h4 { font-size: 1em; margin-bottom: 0.3em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.55em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; } td.num, th.num { text-align: right; }
tr.bad td { background: #fdecea; } code, pre { background: #f6f6f6; }
pre { padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
.example { border: 1px solid #ddd; border-radius: 4px; padding: 0.4em 0.8em; margin: 0.6em 0; }
.pictures { display: flex; flex-wrap: wrap; gap: 0.6em; }
.pictures figure { margin: 0; } .pictures img { width: 300px; border: 1px solid #ccc; }
figcaption { font-size: 0.8em; color: #555; } .muted { color: #666; font-size: 0.9em; }
svg text { font-family: system-ui, sans-serif; }
)";

/// Marks the body with how many images there are and how many did not load (a browser test reads
/// both from the DOM after the load event).
constexpr const char* kImageCheck = R"(<script>
window.addEventListener('load', function () {
  var broken = 0;
  for (var i = 0; i < document.images.length; ++i) {
    var img = document.images[i];
    if (!img.complete || img.naturalWidth === 0) ++broken;
  }
  document.body.setAttribute('data-images', document.images.length);
  document.body.setAttribute('data-images-broken', broken);
});
</script>)";

/// `**bold**` and `` `code` `` in already escaped text.
std::string inlineMarkup(std::string text) {
  for (const auto& [mark, open, close] : {std::tuple{std::string("**"), "<strong>", "</strong>"},
                                          std::tuple{std::string("`"), "<code>", "</code>"}}) {
    std::string out;
    std::size_t at = 0;
    for (;;) {
      const std::size_t a = text.find(mark, at);
      const std::size_t b = a == std::string::npos ? a : text.find(mark, a + mark.size());
      if (b == std::string::npos) break;
      out += text.substr(at, a - at) + open + text.substr(a + mark.size(), b - a - mark.size()) +
             close;
      at = b + mark.size();
    }
    text = out + text.substr(at);
  }
  return text;
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

/// A pipe row's cells: "| a | b |" is {"a", "b"}.
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string body = trim(row);
  if (!body.empty() && body.front() == '|') body.erase(0, 1);
  if (!body.empty() && body.back() == '|') body.pop_back();
  std::stringstream in(body);
  for (std::string cell; std::getline(in, cell, '|');) out.push_back(trim(cell));
  if (!body.empty() && body.back() == '|') out.push_back("");
  return out;
}

bool isRule(const std::string& row) {
  return row.find_first_not_of("|-: \t") == std::string::npos && row.find('-') != std::string::npos;
}

/// The Markdown table `rows` (header, rule, body) as HTML.
std::string table(const std::vector<std::string>& rows) {
  std::vector<bool> numeric;
  if (rows.size() > 1 && isRule(rows[1]))
    for (const auto& c : cells(rows[1])) numeric.push_back(!c.empty() && c.back() == ':');
  auto cellHtml = [&](const char* tag, const std::vector<std::string>& row) {
    std::string html = "<tr>";
    for (std::size_t k = 0; k < row.size(); ++k)
      html += std::string("<") + tag + (k < numeric.size() && numeric[k] ? " class=\"num\"" : "") +
              ">" + inlineMarkup(escapeHtml(row[k])) + "</" + tag + ">";
    return html + "</tr>\n";
  };
  std::string html = "<table>\n<thead>" + cellHtml("th", cells(rows[0])) + "</thead>\n<tbody>\n";
  for (std::size_t r = 1; r < rows.size(); ++r)
    if (r != 1 || !isRule(rows[r])) html += cellHtml("td", cells(rows[r]));
  return html + "</tbody>\n</table>\n";
}

std::string number(double v, const char* format = "%.1f") {
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

/// A bar with its own interval, as its tooltip gives it: "80.0% (16/20) [60.1, 99.9],
/// cluster-robust".
std::string intervalText(const ChartBar& b) {
  char text[128];
  std::snprintf(text, sizeof text, "%.1f%% (%d/%d) [%.1f, %.1f], cluster-robust",
                100 * b.twin.value(), b.twin.successes, b.twin.trials, 100 * b.interval->first,
                100 * b.interval->second);
  return text;
}

}  // namespace

std::string escapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  return out;
}

std::string markdownToHtml(const std::string& markdown) {
  std::string html, paragraph;
  std::vector<std::string> rows;
  auto flush = [&] {
    if (!paragraph.empty()) html += "<p>" + inlineMarkup(escapeHtml(paragraph)) + "</p>\n";
    if (!rows.empty()) html += table(rows);
    paragraph.clear(), rows.clear();
  };
  std::stringstream in(markdown);
  for (std::string line; std::getline(in, line);) {
    const std::string text = trim(line);
    if (text.empty()) {
      flush();
    } else if (text.front() == '#') {
      flush();
      const std::size_t level = text.find_first_not_of('#');
      const std::string h = std::to_string(std::clamp<std::size_t>(level, 2, 4));
      html +=
          "<h" + h + ">" + inlineMarkup(escapeHtml(trim(text.substr(level)))) + "</h" + h + ">\n";
    } else if (text.front() == '|') {
      if (!paragraph.empty()) flush();
      rows.push_back(text);
    } else {
      if (!rows.empty()) flush();
      paragraph += (paragraph.empty() ? "" : " ") + text;
    }
  }
  flush();
  return html;
}

std::string htmlTable(const std::vector<std::string>& header,
                      const std::vector<std::vector<std::string>>& rows,
                      const std::vector<bool>& numeric) {
  auto row = [&](const char* tag, const std::vector<std::string>& cells) {
    std::string html = "<tr>";
    for (std::size_t k = 0; k < cells.size(); ++k)
      html += std::string("<") + tag + (k < numeric.size() && numeric[k] ? " class=\"num\"" : "") +
              ">" + escapeHtml(cells[k]) + "</" + tag + ">";
    return html + "</tr>\n";
  };
  std::string html = "<table>\n<thead>" + row("th", header) + "</thead>\n<tbody>\n";
  for (const auto& r : rows) html += row("td", r);
  return html + "</tbody>\n</table>\n";
}

std::string svgBarChart(const std::string& title, const std::vector<std::string>& series,
                        const std::vector<SvgGroup>& groups) {
  // The PNG chart's layout (chart.cpp) in SVG: 0..100% on a 300 px plot, one slot per bar.
  const int bar_w = 56, gap = 12, group_gap = 40, left = 56, top = 40, plot_h = 300, bottom = 70;
  const char* const colours[] = {"#1f77b4", "#2ca02c", "#9467bd", "#8c564b"};
  const char* const paper_colour = "#ff7f0e";
  int width = left + 20;
  for (const auto& g : groups)
    width += std::max<int>(1, static_cast<int>(g.bars.size())) * (bar_w + gap) + group_gap;
  // Wide enough for the title (about 7.5 px a character at 14 px).
  width = std::max({width, 480, left + static_cast<int>(7.5 * title.size())});
  const int height = top + plot_h + bottom;
  auto y = [&](double v) { return top + (1.0 - std::clamp(v, 0.0, 1.0)) * plot_h; };

  std::string svg = "<svg role=\"img\" width=\"" + std::to_string(width) + "\" height=\"" +
                    std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " +
                    std::to_string(height) + "\">\n<title>" + escapeHtml(title) + "</title>\n";
  svg += "<text x=\"" + std::to_string(left) + "\" y=\"22\" font-size=\"14\">" + escapeHtml(title) +
         "</text>\n";
  for (int pct = 0; pct <= 100; pct += 20) {
    const std::string yy = number(y(pct / 100.0));
    svg += "<line x1=\"" + std::to_string(left) + "\" x2=\"" + std::to_string(width - 10) +
           "\" y1=\"" + yy + "\" y2=\"" + yy + "\" stroke=\"#e2e2e2\"/>";
    svg += "<text x=\"" + std::to_string(left - 8) + "\" y=\"" + number(y(pct / 100.0) + 4) +
           "\" font-size=\"11\" text-anchor=\"end\">" + std::to_string(pct) + "%</text>\n";
  }
  bool any_paper = false, clustered = false, wilson = false;
  int x = left + 16;
  for (const auto& g : groups) {
    const int group_x = x;
    for (std::size_t k = 0; k < g.bars.size(); ++k, x += bar_w + gap) {
      const ChartBar& b = g.bars[k];
      const std::string colour = colours[k % 4];
      const double xm = x + bar_w / 2.0;
      svg += "<g>";
      svg += "<title>" +
             escapeHtml(g.label + (series.size() > 1 ? " (" + series[k] + ")" : "") + ": " +
                        (b.interval ? intervalText(b) : percent(b.twin))) +
             "</title>";
      if (b.twin.trials > 0) {
        const double lo = b.interval ? b.interval->first : b.twin.low();
        const double hi = b.interval ? b.interval->second : b.twin.high();
        (b.interval ? clustered : wilson) = true;
        svg += "<rect x=\"" + std::to_string(x) + "\" y=\"" + number(y(b.twin.value())) +
               "\" width=\"" + std::to_string(bar_w) + "\" height=\"" +
               number(y(0) - y(b.twin.value())) + "\" fill=\"" + colour + "\"/>";
        for (const auto& [x1, y1, x2, y2] :
             {std::tuple{xm, y(lo), xm, y(hi)}, std::tuple{xm - 8, y(lo), xm + 8, y(lo)},
              std::tuple{xm - 8, y(hi), xm + 8, y(hi)}})
          svg += "<line x1=\"" + number(x1) + "\" y1=\"" + number(y1) + "\" x2=\"" + number(x2) +
                 "\" y2=\"" + number(y2) + "\" stroke=\"#333\" stroke-width=\"2\"/>";
        svg += "<text x=\"" + number(xm) + "\" y=\"" + number(y(hi) - 5) +
               "\" font-size=\"11\" text-anchor=\"middle\">" + number(100 * b.twin.value()) +
               "%</text>";
      }
      if (b.paper) {
        any_paper = true;
        svg += "<line x1=\"" + std::to_string(x - 5) + "\" x2=\"" + std::to_string(x + bar_w + 5) +
               "\" y1=\"" + number(y(*b.paper)) + "\" y2=\"" + number(y(*b.paper)) +
               "\" stroke=\"" + paper_colour + "\" stroke-width=\"3\"/>";
      }
      svg += "</g>\n";
    }
    const double centre = (group_x + x - gap) / 2.0;
    svg += "<text x=\"" + number(centre) + "\" y=\"" + std::to_string(top + plot_h + 18) +
           "\" font-size=\"12\" text-anchor=\"middle\">" + escapeHtml(g.label) + "</text>";
    if (!g.note.empty())
      svg += "<text x=\"" + number(centre) + "\" y=\"" + std::to_string(top + plot_h + 34) +
             "\" font-size=\"11\" fill=\"#555\" text-anchor=\"middle\">" + escapeHtml(g.note) +
             "</text>";
    svg += "\n";
    x += group_gap;
  }
  // Legend: each series, the paper where a bar has its value, and which interval.
  int lx = left;
  const std::string ly = std::to_string(height - 14);
  for (std::size_t k = 0; k < series.size(); ++k) {
    svg += "<rect x=\"" + std::to_string(lx) + "\" y=\"" + std::to_string(height - 24) +
           "\" width=\"14\" height=\"12\" fill=\"" + colours[k % 4] + "\"/><text x=\"" +
           std::to_string(lx + 20) + "\" y=\"" + ly + "\" font-size=\"12\">" +
           escapeHtml(series[k]) + "</text>";
    lx += 30 + 8 * static_cast<int>(series[k].size());
  }
  if (any_paper) {
    svg += "<line x1=\"" + std::to_string(lx) + "\" x2=\"" + std::to_string(lx + 20) + "\" y1=\"" +
           std::to_string(height - 18) + "\" y2=\"" + std::to_string(height - 18) + "\" stroke=\"" +
           paper_colour + "\" stroke-width=\"3\"/><text x=\"" + std::to_string(lx + 26) +
           "\" y=\"" + ly + "\" font-size=\"12\">paper (real robot)</text>";
    lx += 160;
  }
  svg += "<text x=\"" + std::to_string(lx) + "\" y=\"" + ly +
         "\" font-size=\"12\" fill=\"#555\">whiskers: 95% " +
         (clustered && wilson ? "Wilson interval; pooled: cluster-robust"
          : clustered         ? "cluster-robust interval"
                              : "Wilson interval") +
         "</text>\n</svg>\n";
  return svg;
}

std::string svgRateChart(const std::string& title, const std::vector<ChartBar>& bars) {
  std::vector<SvgGroup> groups;
  for (const auto& b : bars)
    groups.push_back({b.label, "n = " + std::to_string(b.twin.trials), {b}});
  return svgBarChart(title, {"twin"}, groups);
}

std::string htmlPage(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         escapeHtml(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" +
         escapeHtml(title) + "</h1>\n" + body + kImageCheck + "\n</body>\n</html>\n";
}

}  // namespace scooter::experiment
