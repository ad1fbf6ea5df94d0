// The kite studio's costs (issue #35): `kenka kite from-image` on a 4000 x 3000 photo, against
// decoding that photo alone (the floor: no design can be made faster than its picture is read),
// and `kenka kite tune` of the drawn yakko on one thread against all of them (flights a second,
// and simulated seconds a wall second).
//
// The photo: the shipped yakko drawing scaled up 2.5 times onto a 4000 x 3000 sheet of its paper,
// lit unevenly (a 10 % gradient across it) and with camera noise (sigma 6 of 255, seeded), saved
// as a JPEG of quality 90: a phone's photo of a painting on a table, more or less.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "kenka/aero_table.hpp"
#include "kenka/kite_design.hpp"
#include "studio/from_image.hpp"
#include "studio/kite_tune.hpp"

namespace {

const std::string kAssets = KENKA_BENCH_ASSET_DIR;

const std::string& photo_path() {
  static const std::string path = [] {
    const cv::Mat drawing = cv::imread(kAssets + "/kites/drawings/yakko.png", cv::IMREAD_COLOR);
    cv::Mat big;
    cv::resize(drawing, big, cv::Size(), 2.5, 2.5, cv::INTER_CUBIC);
    cv::Mat sheet(3000, 4000, CV_8UC3, drawing.at<cv::Vec3b>(5, 5));
    big.copyTo(sheet(cv::Rect((4000 - big.cols) / 2, (3000 - big.rows) / 2, big.cols, big.rows)));
    cv::Mat f;
    sheet.convertTo(f, CV_32FC3);
    for (int x = 0; x < f.cols; ++x) f.col(x) *= 0.95 + 0.1 * x / f.cols;
    cv::Mat noise(f.size(), CV_32FC3);
    cv::RNG rng(35);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 6.0);
    f += noise;
    f.convertTo(sheet, CV_8UC3);
    const std::string p = "/tmp/kenka_studio_bench_photo.jpg";
    cv::imwrite(p, sheet, {cv::IMWRITE_JPEG_QUALITY, 90});
    return p;
  }();
  return path;
}

void BM_DecodePhoto4000x3000(benchmark::State& state) {
  std::ifstream in(photo_path(), std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (auto _ : state) benchmark::DoNotOptimize(cv::imdecode(bytes, cv::IMREAD_UNCHANGED));
  state.counters["megapixels"] = 12.0;
}
BENCHMARK(BM_DecodePhoto4000x3000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FromImagePhoto4000x3000(benchmark::State& state) {
  kenka::studio::FromImageOptions opt;
  opt.texture_name = "photo.png";
  std::size_t points = 0;
  for (auto _ : state) {
    const kenka::studio::FromImageResult r =
        kenka::studio::kite_from_image(kenka::studio::read_picture(photo_path()), opt, "photo.jpg");
    points = r.design.outline.size();
    benchmark::DoNotOptimize(r.texture.data);
  }
  state.counters["outline_points"] = static_cast<double>(points);
}
BENCHMARK(BM_FromImagePhoto4000x3000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TuneDrawnYakko(benchmark::State& state) {
  const kenka::KiteDesign d = kenka::load_kite_design(kAssets + "/kites/drawn-yakko.kite");
  const kenka::AeroTable aero = kenka::AeroTable::load(kAssets + "/aero/flat_kite.aero");
  kenka::studio::TuneOptions opt;  // as `kenka kite tune` by default: 4..10 m/s, 3 winds, 30 s
  opt.threads = static_cast<unsigned>(state.range(0));
  int flights = 0;
  double simulated = 0.0;
  for (auto _ : state) {
    const kenka::studio::TuneResult r = kenka::studio::tune_kite(d, aero, opt);
    flights += r.flights;
    simulated += r.seconds_simulated;
  }
  state.counters["flights_per_s"] = benchmark::Counter(flights, benchmark::Counter::kIsRate);
  state.counters["simulated_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["flights"] = flights / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TuneDrawnYakko)
    ->Arg(1)
    ->Arg(static_cast<long>(std::max(1u, std::thread::hardware_concurrency())))
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
