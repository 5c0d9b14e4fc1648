#include "scooter/experiment/chart.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace scooter::experiment {

void writeRateChart(const std::filesystem::path& png, const std::string& title,
                    const std::vector<ChartBar>& bars) {
  const int slot = 150, left = 70, right = 20, top = 60, bottom = 90, plot_h = 360;
  const int width = std::max(560, left + right + slot * static_cast<int>(bars.size()));
  const int height = top + plot_h + bottom;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  auto yOf = [&](double v) {
    return top + static_cast<int>(std::lround((1.0 - std::clamp(v, 0.0, 1.0)) * plot_h));
  };
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225), bar(180, 119, 31), paper(14, 127, 255);

  cv::putText(img, title, {left, 30}, font, 0.6, ink, 1, cv::LINE_AA);
  for (int pct = 0; pct <= 100; pct += 20) {
    const int y = yOf(pct / 100.0);
    cv::line(img, {left, y}, {width - right, y}, grid, 1);
    cv::putText(img, std::to_string(pct) + "%", {8, y + 5}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const ChartBar& b = bars[i];
    const int x0 = left + static_cast<int>(i) * slot + 30, x1 = x0 + slot - 60, xm = (x0 + x1) / 2;
    if (b.twin.trials > 0) {
      cv::rectangle(img, {x0, yOf(b.twin.value())}, {x1, yOf(0)}, bar, cv::FILLED);
      const int lo = yOf(b.interval ? b.interval->first : b.twin.low()),
                hi = yOf(b.interval ? b.interval->second : b.twin.high());
      cv::line(img, {xm, lo}, {xm, hi}, ink, 2);
      cv::line(img, {xm - 10, lo}, {xm + 10, lo}, ink, 2);
      cv::line(img, {xm - 10, hi}, {xm + 10, hi}, ink, 2);
      char text[32];
      std::snprintf(text, sizeof text, "%.1f%%", 100 * b.twin.value());
      cv::putText(img, text, {x0, yOf(b.twin.value()) - 6}, font, 0.45, ink, 1, cv::LINE_AA);
    }
    if (b.paper) {
      const int y = yOf(*b.paper);
      cv::line(img, {x0 - 8, y}, {x1 + 8, y}, paper, 3);
    }
    cv::putText(img, b.label, {x0 - 20, top + plot_h + 24}, font, 0.45, ink, 1, cv::LINE_AA);
    cv::putText(img, "n = " + std::to_string(b.twin.trials), {x0 - 20, top + plot_h + 44}, font,
                0.4, ink, 1, cv::LINE_AA);
  }
  // Legend: the paper only where a bar has its value; the interval as the bars give it.
  const int ly = height - 18;
  const bool any_paper =
      std::any_of(bars.begin(), bars.end(), [](const ChartBar& b) { return b.paper.has_value(); });
  const bool clustered = std::any_of(bars.begin(), bars.end(),
                                     [](const ChartBar& b) { return b.interval.has_value(); });
  cv::rectangle(img, {left, ly - 10}, {left + 20, ly}, bar, cv::FILLED);
  cv::putText(img, clustered ? "twin (95% cluster-robust interval)" : "twin (95% Wilson interval)",
              {left + 28, ly}, font, 0.45, ink, 1, cv::LINE_AA);
  if (any_paper) {
    cv::line(img, {left + 300, ly - 5}, {left + 330, ly - 5}, paper, 3);
    cv::putText(img, "paper (real robot)", {left + 338, ly}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  if (!cv::imwrite(png.string(), img))
    throw std::runtime_error(png.string() + ": cannot write the chart");
}

}  // namespace scooter::experiment
