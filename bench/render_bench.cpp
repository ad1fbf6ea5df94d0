// Rendering the standard 8-kite match (issue #7, match.hpp's standard_match: mixed kites on
// 100 m lines with their tails over the meadow), 10 s into the fight, off-screen on this
// machine's EGL (llvmpipe on the CPU here): a frame drawn and read back with the HUD, at
// 1280x720 and 640x360; and the encoders a stream and a video use, JPEG and H.264. Reported
// with each: the share of a 30 fps frame's budget (33.3 ms) it takes.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "client/render/renderer.hpp"
#include "client/render/video_out.hpp"
#include "kenka/bots.hpp"
#include "kenka/match.hpp"

namespace {

struct Fight {
  kenka::Match match;
  std::vector<kenka::KiteDesign> designs;
};

const Fight& fight() {
  static const Fight f = [] {
    const kenka::AeroTable aero = kenka::AeroTable::load(kenka::asset_dir() + "/aero/flat_kite.aero");
    kenka::MatchConfig c = kenka::standard_match(8, 1);
    Fight out{kenka::make_match(c, aero), kenka::render::designs_of(c)};
    std::vector<kenka::BotKind> kinds;
    for (const auto& p : c.players) {
      kenka::BotKind k;
      kenka::parse_bot_kind(p.bot, k);
      kinds.push_back(k);
    }
    for (int t = 0; t < 1200; ++t) {
      kenka::Inputs in;
      for (std::size_t i = 0; i < kinds.size(); ++i)
        in.players.push_back(kenka::bot_input(kinds[i], out.match.model, out.match.state, static_cast<int>(i), {}));
      kenka::step(out.match.model, out.match.state, in, out.match.workspace);
    }
    return out;
  }();
  return f;
}

kenka::render::Renderer& renderer(int w, int h) {
  static std::unique_ptr<kenka::render::Renderer> r;
  if (!r || r->width() != w || r->height() != h) {
    r.reset();
    r = std::make_unique<kenka::render::Renderer>(w, h);
  }
  return *r;
}

kenka::render::SceneSource source() {
  const Fight& f = fight();
  kenka::render::SceneSource s;
  s.config = &f.match.config;
  s.model = &f.match.model;
  s.state = &f.match.state;
  s.designs = f.designs;
  return s;
}

void budget(benchmark::State& b) {
  // (time per iteration) / (1/30 s): 1 fills a 30 fps frame's time.
  b.counters["of_30fps_budget"] =
      benchmark::Counter(1.0 / 30.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_RenderFrame(benchmark::State& b) {
  const int w = static_cast<int>(b.range(0)), h = static_cast<int>(b.range(1));
  auto& r = renderer(w, h);
  const auto src = source();
  r.set_arena(src);
  const auto cam = kenka::render::place_camera({}, *src.state, 10.0);
  const auto hud = kenka::render::hud_of(src.config, *src.state, 10.0, src.model->dt_s);
  for (auto _ : b) benchmark::DoNotOptimize(r.render(src, cam, hud).data);
  budget(b);
}
BENCHMARK(BM_RenderFrame)->Args({1280, 720})->Args({640, 360})->Unit(benchmark::kMillisecond)->UseRealTime();

cv::Mat frame(int w, int h) {
  auto& r = renderer(w, h);
  const auto src = source();
  r.set_arena(src);
  return r.render(src, kenka::render::place_camera({}, *src.state, 10.0),
                  kenka::render::hud_of(src.config, *src.state, 10.0, src.model->dt_s));
}

void BM_EncodeJpeg(benchmark::State& b) {
  const cv::Mat f = frame(static_cast<int>(b.range(0)), static_cast<int>(b.range(1)));
  std::size_t bytes = 0;
  for (auto _ : b) bytes = kenka::render::jpeg(f, 80).size();
  b.counters["bytes"] = static_cast<double>(bytes);
  budget(b);
}
BENCHMARK(BM_EncodeJpeg)->Args({1280, 720})->Args({640, 360})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodeH264(benchmark::State& b) {
  const int w = static_cast<int>(b.range(0)), h = static_cast<int>(b.range(1));
  const cv::Mat f = frame(w, h);
  const std::string path = "/tmp/kenka-render-bench.mp4";
  {
    kenka::render::VideoOut v(path, 30.0, cv::Size(w, h));
    for (auto _ : b) v.write(f);
    v.close();
  }
  std::remove(path.c_str());
  budget(b);
}
BENCHMARK(BM_EncodeH264)->Args({1280, 720})->Args({640, 360})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
