#include "scooter/experiment/html.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace scooter::experiment {
namespace {

using testing::HasSubstr;
using testing::Not;

TEST(Html, EscapesEveryCharacterThatCouldOpenATagOrCloseAnAttribute) {
  EXPECT_EQ(escapeHtml("<b> & \"q\" 'a'"), "&lt;b&gt; &amp; &quot;q&quot; &#39;a&#39;");
  EXPECT_EQ(escapeHtml("mug_2"), "mug_2");
}

TEST(Html, TheReportsMarkdownBecomesHeadingsTablesAndParagraphs) {
  const std::string html = markdownToHtml(
      "## Table 1: <rates>\n\n| rate | n |\n|---|---:|\n| Detect SR | 96 |\n| a<b | 1 |\n\n"
      "Twin **physical** time:\n`rates.png` here.\n");
  EXPECT_THAT(html, HasSubstr("<h2>Table 1: &lt;rates&gt;</h2>"));
  EXPECT_THAT(html, HasSubstr("<thead><tr><th>rate</th><th class=\"num\">n</th></tr>"));
  EXPECT_THAT(html, HasSubstr("<tr><td>Detect SR</td><td class=\"num\">96</td></tr>"));
  EXPECT_THAT(html, HasSubstr("<td>a&lt;b</td>"));
  EXPECT_THAT(html, Not(HasSubstr("---")));  // the rule row is not a row
  EXPECT_THAT(
      html, HasSubstr("<p>Twin <strong>physical</strong> time: <code>rates.png</code> here.</p>"));
}

TEST(Html, TheRateChartDrawsEachBarWithItsIntervalAndThePapersValue) {
  const std::string svg = svgRateChart(
      "8.1 <twin>", {{"Detect SR", Rate{90, 96}, 0.923}, {"Grasp SR", Rate{0, 0}, std::nullopt}});
  EXPECT_THAT(svg, HasSubstr("<title>Detect SR: 93.8% (90/96) [87.0, 97.1]</title>"));
  EXPECT_THAT(svg, HasSubstr(">93.8%</text>"));
  EXPECT_THAT(svg, HasSubstr("8.1 &lt;twin&gt;"));
  EXPECT_THAT(svg, HasSubstr("paper (real robot)"));
  EXPECT_THAT(svg, HasSubstr("95% Wilson interval"));
  // The bar without attempts is named but not drawn: one bar rectangle and the legend's.
  std::size_t rects = 0;
  for (std::size_t p = svg.find("<rect"); p != std::string::npos; p = svg.find("<rect", p + 1))
    ++rects;
  EXPECT_EQ(rects, 2u);
}

TEST(Html, PairedBarsNameEachSeriesAndCarryTheirNotes) {
  const std::string svg = svgBarChart(
      "regress", {"base", "new"},
      {{"Grasp SR", "p (drop) 0.031", {{"base", Rate{88, 90}, {}}, {"new", Rate{15, 18}, {}}}}});
  EXPECT_THAT(svg, HasSubstr("<title>Grasp SR (base): 97.8% (88/90)"));
  EXPECT_THAT(svg, HasSubstr("<title>Grasp SR (new): 83.3% (15/18)"));
  EXPECT_THAT(svg, HasSubstr(">p (drop) 0.031</text>"));
}

TEST(Html, APageIsSelfContained) {
  const std::string page = htmlPage("a <b>", "<p>x</p>");
  EXPECT_THAT(page, HasSubstr("<title>a &lt;b&gt;</title>"));
  EXPECT_THAT(page, HasSubstr("<meta charset=\"utf-8\">"));
  EXPECT_THAT(page, HasSubstr("data-images-broken"));
  EXPECT_THAT(page, Not(HasSubstr("http")));
}

}  // namespace
}  // namespace scooter::experiment
