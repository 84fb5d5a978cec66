// Videos of replays: the raster's triangles, lines and depth; the camera's framing and
// following; which recorded frame each video frame shows; a scene that draws the robot where
// its pose puts it; and the settings a video file can be made with.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/cli/progress_bar.h"
#include "worker/video/camera.h"
#include "worker/video/raster.h"
#include "worker/video/render_video.h"
#include "worker/video/replay_scene.h"
#include "worker/video/video_file.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::HasSubstr;

const Rgb kWhite{1, 1, 1};
const Rgb kRed{1, 0, 0};
const Rgb kBlue{0, 0, 1};

// The pixel at (x, y) as 0xRRGGBB.
std::uint32_t Pixel(const Image& image, int x, int y) {
  const std::uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
  return (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
}

// A square facing the camera, `depth` metres ahead, `half` wide each way.
void Square(Raster& raster, double depth, double half, Rgb colour) {
  const Eigen::Vector3d a(-half, -half, -depth), b(half, -half, -depth), c(half, half, -depth),
      d(-half, half, -depth);
  raster.Triangle(a, b, c, colour);
  raster.Triangle(a, c, d, colour);
}

TEST(Raster, ATriangleCoversThePixelsInsideItAndNoOthers) {
  Raster raster(64, 64, 90, 0.1, kWhite);
  Square(raster, 10, 5, kRed);  // At 90 degrees, 10 m ahead spans 20 m: a quarter of each side.
  const Image image = raster.Downsampled(1);
  EXPECT_EQ(Pixel(image, 32, 32), 0xff0000u);
  EXPECT_EQ(Pixel(image, 20, 20), 0xff0000u);
  EXPECT_EQ(Pixel(image, 12, 12), 0xffffffu);
  EXPECT_EQ(Pixel(image, 2, 60), 0xffffffu);
}

TEST(Raster, TheNearerSurfaceWinsInEitherOrder) {
  for (const bool near_first : {true, false}) {
    Raster raster(32, 32, 90, 0.1, kWhite);
    if (near_first) Square(raster, 5, 1, kBlue);
    Square(raster, 10, 8, kRed);
    if (!near_first) Square(raster, 5, 1, kBlue);
    const Image image = raster.Downsampled(1);
    EXPECT_EQ(Pixel(image, 16, 16), 0x0000ffu) << near_first;
    EXPECT_EQ(Pixel(image, 3, 3), 0xff0000u) << near_first;
  }
}

TEST(Raster, ATriangleThroughTheNearPlaneDrawsOnlyItsPartInFront) {
  Raster raster(32, 32, 90, 0.5, kWhite);
  // The ground under a camera looking ahead: from behind it to 20 m ahead.
  raster.Triangle({-10, -2, 5}, {10, -2, 5}, {0, -2, -20}, kRed);
  const Image image = raster.Downsampled(1);
  EXPECT_EQ(Pixel(image, 16, 30), 0xff0000u);  // Below the centre: the ground.
  EXPECT_EQ(Pixel(image, 16, 2), 0xffffffu);   // Above the horizon: nothing.
}

TEST(Raster, ALineShowsOnTheSurfaceItLiesOnButNotBehindANearerOne) {
  Raster raster(32, 32, 90, 0.1, kWhite);
  Square(raster, 10, 10, kRed);
  raster.Line({-10, 0, -10.01}, {10, 0, -10.01}, kBlue, 1, 2e-3);  // On the square, rounded.
  raster.Line({0, -10, -10.5}, {0, 10, -10.5}, kBlue, 1, 2e-3);    // Behind it.
  raster.Line({-10, 5, -10.01}, {10, 5, -10.01}, kBlue, 1);        // Not on a surface.
  const Image image = raster.Downsampled(1);
  EXPECT_EQ(Pixel(image, 8, 16), 0x0000ffu);
  EXPECT_EQ(Pixel(image, 16, 8), 0xff0000u);
  EXPECT_EQ(Pixel(image, 4, 8), 0xff0000u);
}

TEST(Raster, ColoursAtTheCornersBlendAcrossTheTriangle) {
  Raster raster(64, 64, 90, 0.1, kWhite);
  const Rgb black{0, 0, 0};
  raster.Triangle({-20, -20, -10}, {20, -20, -10}, {0, 20, -10}, black, black, kWhite);
  const Image image = raster.Downsampled(1);
  const auto grey = [&image](int y) { return Pixel(image, 32, y) & 0xff; };
  EXPECT_LT(grey(60), grey(32));  // Darker towards the black corners at the bottom.
  EXPECT_LT(grey(32), grey(4));
}

TEST(Raster, ALineFarLongerThanTheFrameIsDrawnAcrossIt) {
  Raster raster(32, 32, 90, 0.1, kWhite);
  raster.Line({-1e4, 0, -10}, {1e4, 0, -10}, kBlue, 1);
  const Image image = raster.Downsampled(1);
  EXPECT_EQ(Pixel(image, 0, 16), 0x0000ffu);
  EXPECT_EQ(Pixel(image, 31, 16), 0x0000ffu);
}

TEST(Raster, DownsamplingAveragesEachBlock) {
  Raster raster(2, 2, 90, 0.1, kWhite);
  raster.Line({-1, 0.5, -1}, {1, 0.5, -1}, Rgb{0, 0, 0}, 1);  // The top row black.
  const Image image = raster.Downsampled(2);
  ASSERT_EQ(image.width, 1);
  EXPECT_EQ(Pixel(image, 0, 0), 0x808080u);
}

TEST(Camera, TheTargetIsStraightAheadAndUpIsUp) {
  Camera camera;
  camera.eye = {3, -5, 4};
  camera.target = {1, 1, 0};
  const Eigen::Vector3d ahead = ToView(camera, camera.target);
  EXPECT_NEAR(ahead.x(), 0, 1e-12);
  EXPECT_NEAR(ahead.y(), 0, 1e-12);
  EXPECT_NEAR(ahead.z(), -(camera.target - camera.eye).norm(), 1e-12);
  EXPECT_GT(ToView(camera, camera.target + Eigen::Vector3d(0, 0, 1)).y(), 0);
}

TEST(Camera, TheViewersFramingStandsOffByTheRobotsSize) {
  const Eigen::AlignedBox3d small(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  const Camera near = ViewerFraming(small);  // Diagonal under 5 m: 5 m.
  EXPECT_TRUE(near.target.isApprox(Eigen::Vector3d(0.5, 0.5, 0.5)));
  EXPECT_TRUE((near.eye - near.target).isApprox(5 * Eigen::Vector3d(0.6, -1.0, 0.6)));
  const Eigen::AlignedBox3d large(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0));
  const Camera far = ViewerFraming(large);
  EXPECT_TRUE((far.eye - far.target).isApprox(20 * Eigen::Vector3d(0.6, -1.0, 0.6)));
}

TEST(Camera, AStillCameraFitsTheWholeWalkInTheFrameAndNoMore) {
  const Eigen::AlignedBox3d walk(Eigen::Vector3d(-2, -1, 0), Eigen::Vector3d(18, 3, 1));
  for (const double aspect : {16.0 / 9.0, 4.0 / 3.0, 0.5}) {
    const Camera camera = FramingToFit(walk, aspect);
    const double half = std::tan(0.5 * camera.vertical_fov_deg * std::numbers::pi / 180.0);
    double widest = 0;  // The largest share of the frame a corner reaches, along x or y.
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d v =
          ToView(camera, walk.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)));
      ASSERT_LT(v.z(), 0);
      widest = std::max(
          {widest, std::abs(v.x()) / (aspect * half * -v.z()), std::abs(v.y()) / (half * -v.z())});
    }
    EXPECT_LE(widest, 0.9 + 1e-9) << aspect;
    EXPECT_GE(widest, 0.9 - 1e-6) << aspect;  // Any nearer and a corner leaves the frame.
    EXPECT_TRUE((camera.eye - camera.target)
                    .normalized()
                    .isApprox(Eigen::Vector3d(0.6, -1.0, 0.6).normalized()));
  }
}

TEST(Camera, AFollowingCameraCatchesUpOverTheGroundAndKeepsItsHeight) {
  const Eigen::AlignedBox3d start(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1));
  FollowCamera camera(start, 0.5);
  const Camera first = camera.Next(start, 0.0);
  const Eigen::AlignedBox3d moved(Eigen::Vector3d(9, -1, 3), Eigen::Vector3d(11, 1, 4));
  const Camera step = camera.Next(moved, 0.5);
  EXPECT_NEAR(step.target.x(), 10 * (1 - std::exp(-1.0)), 1e-9);
  Camera later = step;
  for (int i = 0; i < 100; ++i) later = camera.Next(moved, 0.5);
  EXPECT_NEAR(later.target.x(), 10, 1e-9);
  EXPECT_DOUBLE_EQ(later.target.z(), first.target.z());
  EXPECT_TRUE((later.eye - later.target).isApprox(first.eye - first.target));
}

// `steps` steps recorded every `every`, of a body that moves 1 m along x per second.
pb::Trajectory Sliding(std::uint32_t steps, std::uint32_t every) {
  pb::Trajectory trajectory;
  trajectory.set_time_step_s(0.01);
  trajectory.set_every_steps(every);
  pb::TrajectoryBox& box = *trajectory.add_bodies()->add_boxes();
  for (double v : {0.0, 0.0, 0.0}) box.add_center(v);
  for (double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) box.add_rotation(v);
  for (double v : {2.0, 1.0, 0.5}) box.add_size(v);
  for (std::uint32_t s = 0; s <= steps; s += every) {
    pb::TrajectoryFrame& frame = *trajectory.add_frames();
    frame.set_step(s);
    for (double v : {0.01 * s, 0.0, 0.25, 1.0, 0.0, 0.0, 0.0}) frame.add_poses(v);
  }
  return trajectory;
}

TEST(FrameSchedule, EachVideoFrameShowsTheRecordedFrameOfItsTime) {
  const pb::Trajectory every_step = Sliding(1500, 1);
  const std::vector<std::size_t> real_time = FrameSchedule(every_step, 25, 1);
  ASSERT_EQ(real_time.size(), 375u);  // 15 s at 25 frames a second.
  for (std::size_t k = 0; k < real_time.size(); ++k) ASSERT_EQ(real_time[k], 4 * k);
  const std::vector<std::size_t> fast = FrameSchedule(every_step, 10, 3);
  ASSERT_EQ(fast.size(), 50u);  // 5 s.
  EXPECT_EQ(fast[1], 30u);
  // Recorded every 5 steps, a frame every 4: the last recorded at or before.
  const std::vector<std::size_t> coarse = FrameSchedule(Sliding(1500, 5), 25, 1);
  ASSERT_EQ(coarse.size(), 375u);
  EXPECT_EQ(coarse[1], 0u);  // Step 4: step 0's frame.
  EXPECT_EQ(coarse[2], 1u);  // Step 8: step 5's.
  EXPECT_EQ(coarse[5], 4u);  // Step 20.
  EXPECT_EQ(FrameSchedule(Sliding(0, 1), 25, 1).size(), 1u);
  EXPECT_TRUE(FrameSchedule(pb::Trajectory(), 25, 1).empty());
}

// Pixels of `image` that differ from the 3D view's background.
int Drawn(const Image& image, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = x0; x < x1; ++x) n += Pixel(image, x, y) != 0xf4f6f8u;
  }
  return n;
}

TEST(ReplayScene, DrawsTheRobotWhereItsPoseIsAndMeasuresItsBounds) {
  const pb::Trajectory trajectory = Sliding(1000, 100);
  const ReplayScene scene(trajectory);
  ASSERT_EQ(scene.frames(), 11u);
  const Eigen::AlignedBox3d start = scene.RobotBounds(0);
  EXPECT_TRUE(start.min().isApprox(Eigen::Vector3d(-1, -0.5, 0)));
  EXPECT_TRUE(start.max().isApprox(Eigen::Vector3d(1, 0.5, 0.5)));
  EXPECT_NEAR(scene.RobotBounds(10).center().x(), 10, 1e-12);

  // A camera straight above, so that the ground's grid is out of sight.
  Camera camera;
  camera.eye = {0, -0.01, 30};
  camera.target = {0, 0, 0};
  camera.vertical_fov_deg = 10;
  const Image at_start = scene.Render(0, camera, 64, 64, 2);
  EXPECT_NE(Pixel(at_start, 32, 32), 0xf4f6f8u);           // The box's top, lit.
  const Image moved = scene.Render(1, camera, 64, 64, 2);  // 1 m to the right.
  EXPECT_LT(Drawn(moved, 0, 24), Drawn(at_start, 0, 24));
  EXPECT_GT(Drawn(moved, 40, 64), Drawn(at_start, 40, 64));
  // A top face lit from above is lighter than the box's side seen from the front.
  camera.eye = {0, -30, 0.25};
  camera.target = {0, 0, 0.25};
  const Image side = scene.Render(0, camera, 64, 64, 1);
  EXPECT_NE(Pixel(side, 32, 32), Pixel(at_start, 32, 32));
}

TEST(RenderVideo, HandsEveryFrameToTheSinkAndStopsAtItsFailure) {
  const pb::Trajectory trajectory = Sliding(100, 1);
  VideoSettings settings;
  settings.width = 32;
  settings.height = 16;
  settings.fps = 20;
  int frames = 0;
  std::size_t reported = 0;
  ASSERT_TRUE(RenderVideo(
                  trajectory, settings,
                  [&](const Image& image) {
                    EXPECT_EQ(image.width, 32);
                    EXPECT_EQ(image.height, 16);
                    ++frames;
                    return Status::Ok();
                  },
                  [&](std::size_t done, std::size_t total) {
                    EXPECT_EQ(total, 20u);
                    reported = done;
                  })
                  .ok());
  EXPECT_EQ(frames, 20);  // 1 s at 20 frames a second.
  EXPECT_EQ(reported, 20u);
  frames = 0;
  const Status stopped = RenderVideo(trajectory, settings, [&](const Image&) {
    return ++frames == 3 ? Status(Failure("disk full")) : Status::Ok();
  });
  EXPECT_EQ(stopped.error(), "disk full");
  EXPECT_EQ(frames, 3);
  EXPECT_THAT(
      RenderVideo(pb::Trajectory(), settings, [](const Image&) { return Status::Ok(); }).error(),
      HasSubstr("no frames"));
}

TEST(VideoFile, TheFormatIsTheExtensionsAndTheSettingsAreChecked) {
  EXPECT_EQ(*VideoFormatOf("a/b.mp4"), VideoFormat::kMp4);
  EXPECT_EQ(*VideoFormatOf("b.gif"), VideoFormat::kGif);
  EXPECT_THAT(VideoFormatOf("b.avi").failure().message, HasSubstr("b.avi: expected"));
  VideoSettings s;
  EXPECT_TRUE(CheckVideoSettings(s, VideoFormat::kMp4).ok());
  s.width = 641;
  EXPECT_THAT(CheckVideoSettings(s, VideoFormat::kMp4).error(), HasSubstr("even"));
  EXPECT_TRUE(CheckVideoSettings(s, VideoFormat::kGif).ok());
  s.width = 8;
  EXPECT_THAT(CheckVideoSettings(s, VideoFormat::kGif).error(), HasSubstr("8x360"));
  s = VideoSettings();
  s.fps = 0;
  EXPECT_THAT(CheckVideoSettings(s, VideoFormat::kGif).error(), HasSubstr("--video-fps 0"));
  s = VideoSettings();
  s.speed = std::nan("");
  EXPECT_THAT(CheckVideoSettings(s, VideoFormat::kGif).error(), HasSubstr("--video-speed"));

  VideoSettings parsed;
  ASSERT_TRUE(ParseVideoSize("320x240", &parsed).ok());
  EXPECT_EQ(parsed.width, 320);
  EXPECT_EQ(parsed.height, 240);
  for (const char* bad : {"320", "320x", "x240", "320x240x2", "320*240", "320x240 "}) {
    EXPECT_THAT(ParseVideoSize(bad, &parsed).error(), HasSubstr("WIDTHxHEIGHT")) << bad;
  }
}

TEST(ProgressBar, FillsInProportion) {
  EXPECT_EQ(ProgressBar::Text("video", 0, 4, 8), "video [........] 0/4");
  EXPECT_EQ(ProgressBar::Text("video", 3, 4, 8), "video [######..] 3/4");
  EXPECT_EQ(ProgressBar::Text("video", 4, 4, 8), "video [########] 4/4");
  EXPECT_EQ(ProgressBar::Text("none", 0, 0, 4), "none [####] 0/0");
}

TEST(ProgressBar, OnATerminalTheFullBarEndsItsLine) {
  int terminal = -1;
  int side = -1;
  ASSERT_EQ(openpty(&terminal, &side, nullptr, nullptr, nullptr), 0);
  std::FILE* stream = fdopen(side, "w");
  ASSERT_NE(stream, nullptr);
  {
    ProgressBar bar("videos", stream);
    bar.Update(1, 2);
    bar.Update(2, 2);
    std::fputs("next line", stream);  // What is printed after it starts on its own line.
    std::fflush(stream);
  }  // Its end adds no second newline.
  std::fclose(stream);
  std::string seen;
  char buffer[512];
  for (ssize_t n; (n = read(terminal, buffer, sizeof(buffer))) > 0;) seen.append(buffer, n);
  close(terminal);
  // The terminal turns "\n" into "\r\n".
  EXPECT_EQ(seen, "\r" + ProgressBar::Text("videos", 1, 2, 30) + "\r" +
                      ProgressBar::Text("videos", 2, 2, 30) + "\r\nnext line");
}

}  // namespace
}  // namespace ribo
