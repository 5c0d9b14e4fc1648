// The MP4 writer (--video): frames written come back when the file is read. Label: quick.

#include "scooter/interface/video.hpp"

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include <filesystem>

namespace scooter::interface {
namespace {

TEST(Video, FramesWrittenAreReadBack) {
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / "video_test.mp4";
  std::filesystem::remove(path);
  {
    VideoWriter video(path, 320, 240, 10);
    for (int i = 0; i < 12; ++i) {
      wire::RgbImage frame;
      frame.width_px = 320;
      frame.height_px = 240;
      frame.data.assign(320 * 240 * 3, static_cast<std::uint8_t>(20 * i));
      video.add(frame);
    }
    EXPECT_EQ(video.frames(), 12);
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  cv::VideoCapture in(path.string());
  ASSERT_TRUE(in.isOpened());
  int read = 0;
  for (cv::Mat frame; in.read(frame);) {
    EXPECT_EQ(frame.cols, 320);
    ++read;
  }
  EXPECT_EQ(read, 12);
}

TEST(Video, AnUnwritablePathIsAClearError) {
  EXPECT_THROW(VideoWriter("/nonexistent/folder/x.mp4", 320, 240, 10), std::runtime_error);
  EXPECT_THROW(VideoWriter(std::filesystem::path(testing::TempDir()) / "y.mp4", 0, 240, 10),
               std::invalid_argument);
}

}  // namespace
}  // namespace scooter::interface
