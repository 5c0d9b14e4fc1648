#pragma once
// The pieces of the results' HTML pages (report.html, sweep.html, regress --html): escaping, the
// Markdown the reports write turned into HTML, bar charts as inline SVG, and a self-contained
// page (its style inline, no network). Plain string building; every text that comes from a run
// (an object's name, a failure's detail) goes through escapeHtml.

#include <string>
#include <string_view>
#include <vector>

#include "scooter/experiment/chart.hpp"

namespace scooter::experiment {

/// `text` with &, <, >, " and ' as entities: safe in an element's text and in a quoted attribute.
std::string escapeHtml(std::string_view text);

/// The Markdown that `report`, `sweep report` and `regress` write, as HTML: `#`-headings, pipe
/// tables (the first row the header; a `---:` column right-aligned), paragraphs, `**bold**` and
/// `` `code` ``. Everything else is text, escaped.
std::string markdownToHtml(const std::string& markdown);

/// A table of plain text cells (each escaped); `numeric` columns right-aligned.
std::string htmlTable(const std::vector<std::string>& header,
                      const std::vector<std::vector<std::string>>& rows,
                      const std::vector<bool>& numeric = {});

/// A bar group of an SVG chart: one bar per series (ChartBar's rate, interval and paper marker),
/// the group's label under it and an optional second line (a p-value, n).
struct SvgGroup {
  std::string label, note;
  std::vector<ChartBar> bars;
};

/// A bar chart (0..100%) as an inline <svg>: per group one bar per `series` (coloured by series,
/// named in the legend), each with its 95% interval as a whisker, its value printed above it and a
/// <title> tooltip with percent(); the paper's value, where a bar has one, as an orange line.
std::string svgBarChart(const std::string& title, const std::vector<std::string>& series,
                        const std::vector<SvgGroup>& groups);
/// The report's rates chart (rates.png's bars) as inline SVG: one series, "twin".
std::string svgRateChart(const std::string& title, const std::vector<ChartBar>& bars);

/// A whole page: the doctype, UTF-8, `title`, the inline style sheet and `body` (HTML). A script
/// at the end marks the body, once the page has loaded, with data-images (its <img> count) and
/// data-images-broken (those that did not load), for a browser test to read from the DOM.
std::string htmlPage(const std::string& title, const std::string& body);

}  // namespace scooter::experiment
