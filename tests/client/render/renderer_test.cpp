// The renderer on a fixed scene: a kite flown for 10 s in the core, seen from a fixed camera.
// Where the kite's colour, its line, the sky and the ground appear is checked against a pinhole
// camera computed here independently of the renderer's matrices (u = W/2 + f x/z, f = (H/2) /
// tan(fov/2)), and the whole frame against a golden image (PSNR, tests/client/render/golden/).
#include "client/render/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "kenka/scenario.hpp"
#include "tests/fixture.hpp"

namespace kenka::render {
namespace {

constexpr int kW = 320, kH = 180;

struct FixedScene {
  Flight flight;
  Camera cam;
  std::vector<KiteDesign> designs;
};

FixedScene fixed_scene() {
  FlyScenario sc;
  sc.design = test::design("rectangle");
  sc.line_m = 30.0;
  FixedScene s{make_flight(sc, test::aero()), {}, {sc.design}};
  test::fly_ticks(sc, s.flight, 1200);
  const Vec3 kite = s.flight.state.fliers[0].kite.x;
  // From below the kite, to its side and upwind, looking up at it: the kite large, the line
  // coming up to it, the horizon low in the frame.
  s.cam.eye = kite + Vec3(-4.0, -9.0, -3.0);
  s.cam.target = kite;
  return s;
}

// The pinhole projection, from the camera's basis (not the renderer's matrices).
bool pinhole(const Camera& c, const Vec3& p, double& u, double& v) {
  const Vec3 f = (c.target - c.eye).normalized(), s = f.cross(c.up).normalized(), up = s.cross(f);
  const Vec3 d = p - c.eye;
  const double z = d.dot(f);
  if (z <= 0) return false;
  const double focal = 0.5 * kH / std::tan(0.5 * c.fov_y_deg * kPi / 180.0);
  u = 0.5 * kW + focal * d.dot(s) / z;
  v = 0.5 * kH - focal * d.dot(up) / z;
  return true;
}

cv::Vec3b at(const cv::Mat& img, double u, double v) {
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(v)), static_cast<int>(std::lround(u)));
}

class RendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene = fixed_scene();
    src.model = &scene.flight.model;
    src.state = &scene.flight.state;
    src.designs = scene.designs;
    renderer = std::make_unique<Renderer>(kW, kH);
    renderer->set_arena(src);
    Hud hud;
    hud.show = false;
    frame = renderer->render(src, scene.cam, hud);
  }
  FixedScene scene;
  SceneSource src;
  std::unique_ptr<Renderer> renderer;
  cv::Mat frame;
};

TEST_F(RendererTest, TheKitesColourIsWhereItsPositionProjects) {
  ASSERT_EQ(frame.cols, kW);
  ASSERT_EQ(frame.rows, kH);
  const FlierState& f = scene.flight.state.fliers[0];
  // A point on the sail between its centre (the mon) and its edge (the border band).
  const Vec3 p = f.kite.x + f.kite.q * Vec3(0.25 * scene.flight.model.fliers[0].kite.span_m, 0.0, 0.0);
  double u, v;
  ASSERT_TRUE(pinhole(scene.cam, p, u, v));
  ASSERT_GT(u, 0);
  ASSERT_LT(u, kW);
  const cv::Vec3b c = at(frame, u, v);  // BGR
  EXPECT_GT(c[2], c[1] + 60) << "vermilion: red over green at (" << u << ", " << v << ")";
  EXPECT_GT(c[2], c[0] + 60) << "vermilion: red over blue";
  // The renderer's own projection agrees with the pinhole to a pixel.
  cv::Point2d px;
  ASSERT_TRUE(renderer->project(p, px));
  EXPECT_NEAR(px.x, u, 1.0);
  EXPECT_NEAR(px.y, v, 1.0);
}

TEST_F(RendererTest, SkyAboveGroundBelowAndTheLineIsSeen) {
  for (int x = 0; x < kW; x += 40) {
    const cv::Vec3b sky = frame.at<cv::Vec3b>(2, x), ground = frame.at<cv::Vec3b>(kH - 3, x);
    EXPECT_GT(sky[0], sky[2]) << "sky blue at the top, column " << x;
    EXPECT_GT(ground[1], ground[2]) << "grass green at the bottom, column " << x;
    EXPECT_GT(ground[1], ground[0]) << "grass green at the bottom, column " << x;
  }
  // A line node 3 m below the kite: light against the sky beside it (within a pixel of where
  // it projects: the ribbon is 1.5 px wide).
  const auto& line = scene.flight.state.fliers[0].line.x;
  const Vec3 node = line[line.size() - 4];
  double u, v;
  ASSERT_TRUE(pinhole(scene.cam, node, u, v));
  ASSERT_TRUE(u > 10 && u < kW - 10 && v > 2 && v < kH - 2) << "(" << u << ", " << v << ")";
  const cv::Vec3b beside = at(frame, u + 8, v);
  int most = 0;
  for (int du = -1; du <= 1; ++du)
    for (int dv = -1; dv <= 1; ++dv) {
      const cv::Vec3b on = at(frame, u + du, v + dv);
      most = std::max(most, std::abs(int(on[1]) - int(beside[1])) + std::abs(int(on[2]) - int(beside[2])));
    }
  EXPECT_GT(most, 60) << "the line stands out from the sky at (" << u << ", " << v << ")";
}

TEST_F(RendererTest, MatchesTheGoldenImage) {
  const std::string golden = std::string(KENKA_TEST_SOURCE_DIR) + "/client/render/golden/fixed_scene.png";
  if (std::getenv("KENKA_WRITE_GOLDEN")) {
    ASSERT_TRUE(cv::imwrite(golden, frame));
    GTEST_SKIP() << "wrote " << golden;
  }
  const cv::Mat want = cv::imread(golden);
  ASSERT_FALSE(want.empty()) << "no golden image at " << golden << " (KENKA_WRITE_GOLDEN=1 makes it)";
  ASSERT_EQ(want.size(), frame.size());
  // PSNR over 30 dB: the same scene (another llvmpipe or GPU rounds a little differently).
  EXPECT_GT(cv::PSNR(frame, want), 30.0);
}

// A sail's own picture (issue #35) is drawn over the outline's box, its top row at the sail's
// top and its see-through part not drawn at all: a picture whose right half is green above and
// magenta below, and whose left half is clear, on the fixed scene's rectangle.
TEST_F(RendererTest, TheSailsOwnPictureIsDrawnOnItAlphaIncluded) {
  const std::string path = ::testing::TempDir() + "/half_clear_sail.png";
  cv::Mat pic(64, 64, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  pic(cv::Rect(32, 0, 32, 32)).setTo(cv::Scalar(0, 255, 0, 255));     // BGRA: green, top right
  pic(cv::Rect(32, 32, 32, 32)).setTo(cv::Scalar(255, 0, 255, 255));  // magenta, bottom right
  ASSERT_TRUE(cv::imwrite(path, pic));
  src.designs[0].texture_path = path;
  Renderer textured(kW, kH);
  textured.set_arena(src);
  Hud hud;
  hud.show = false;
  const cv::Mat img = textured.render(src, scene.cam, hud);
  const FlierState& f = scene.flight.state.fliers[0];
  const KiteModel& km = scene.flight.model.fliers[0].kite;
  double lo = 1e9, hi = -1e9;  // the outline's box up the sail, in the body frame
  for (const Vec3& p : km.outline_body) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  const auto seen = [&](double across, double up) {
    const Vec3 p = f.kite.x + f.kite.q * Vec3(across * km.span_m, lo + up * (hi - lo), 0.0);
    double u, v;
    EXPECT_TRUE(pinhole(scene.cam, p, u, v));
    return at(img, u, v);  // BGR
  };
  const cv::Vec3b top_right = seen(0.25, 0.75), bottom_right = seen(0.25, 0.25), left = seen(-0.25, 0.5);
  EXPECT_GT(top_right[1], top_right[2] + 60) << "green above";
  EXPECT_GT(top_right[1], top_right[0] + 60) << "green above";
  EXPECT_GT(bottom_right[2], bottom_right[1] + 60) << "magenta below";
  EXPECT_GT(bottom_right[0], bottom_right[1] + 60) << "magenta below";
  // The clear half shows what is behind the sail (the sky: blue over red), not washi's vermilion.
  EXPECT_GT(left[0], left[2]) << "the sky through the clear half";
  // The same picture carried as the match's PNG bytes (a replay's, a host's), with no file.
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", pic, png));
  MatchConfig carried;
  carried.players.resize(1);
  carried.players[0].kite = "carried";
  set_texture(carried.players[0], std::string(png.begin(), png.end()));
  SceneSource with_bytes = src;
  with_bytes.designs[0].texture_path.clear();
  with_bytes.config = &carried;
  Renderer from_bytes(kW, kH);
  from_bytes.set_arena(with_bytes);
  EXPECT_GT(cv::PSNR(from_bytes.render(with_bytes, scene.cam, hud), img), 40.0) << "as from the file";
  // A picture that cannot be read leaves washi, and the frame is drawn.
  src.designs[0].texture_path = ::testing::TempDir() + "/no_such_sail.png";
  Renderer plain(kW, kH);
  plain.set_arena(src);
  const cv::Mat washi = plain.render(src, scene.cam, hud);
  EXPECT_GT(cv::PSNR(washi, frame), 40.0) << "as without a picture";
}

TEST(Camera, ParsesItsKinds) {
  CameraChoice c;
  std::string why;
  EXPECT_TRUE(parse_camera("follow:3", c, why));
  EXPECT_EQ(c.kind, CameraKind::Follow);
  EXPECT_EQ(c.player, 3);
  EXPECT_TRUE(parse_camera("eye", c, why));
  EXPECT_EQ(c.player, 0);
  EXPECT_FALSE(parse_camera("drone", c, why));
  EXPECT_NE(why.find("unknown camera 'drone'"), std::string::npos);
  EXPECT_FALSE(parse_camera("orbit:2", c, why));
  EXPECT_FALSE(parse_camera("eye:x", c, why));
}

}  // namespace
}  // namespace kenka::render
