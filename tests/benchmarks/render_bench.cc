// Off-screen rendering throughput (OSMesa / llvmpipe, no GPU): frames per
// second of MuJoCo's renderer with readPixels, with and without the replay
// overlay and H.264 encoding, at 640x480 and 1280x720, for the quality
// settings RendererOptions offers.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <string>
#include <vector>

#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/render.h"
#include "pathwarp/sim/video_writer.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp {
namespace {

struct Scene {
  MjModelPtr m;
  MjDataPtr d;
};

// the docking scenario with a loading bay, the vehicle at its start
Scene MakeScene() {
  Scenario s = LoadScenario(std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-free.yaml");
  s.obstacles = {{{40, -70}, {66, -70}, {66, -10}, {40, -10}},
                 {{94, -70}, {130, -70}, {130, -10}, {94, -10}}};
  Scene scene;
  scene.m = LoadModelFromString(BuildMjcf(s));
  scene.d = MakeData(scene.m.get());
  mj_forward(scene.m.get(), scene.d.get());
  return scene;
}

// args: width, height, shadows, multisamples, overlay, encode
void BM_Render(benchmark::State& state) {
  Scene scene = MakeScene();
  RendererOptions opt;
  opt.width = static_cast<int>(state.range(0));
  opt.height = static_cast<int>(state.range(1));
  opt.shadows = state.range(2) != 0;
  opt.multisamples = static_cast<int>(state.range(3));
  const bool with_overlay = state.range(4) != 0;
  const bool encode = state.range(5) != 0;
  OffscreenRenderer renderer(scene.m.get(), opt);
  renderer.SetCamera(
      FrameBox(scene.m.get(),
               Eigen::AlignedBox3d(Eigen::Vector3d(-1.5, -2, 0), Eigen::Vector3d(3.5, 1.5, 0.4)),
               opt.width, opt.height, 90, -70));

  // an overlay like a replay's: two traces of 400 points, two goal boxes, text
  std::vector<Eigen::Vector2d> trace_a, trace_b;
  for (int k = 0; k < 400; ++k) {
    trace_a.emplace_back(0.005 * k, 0.3 * std::sin(0.01 * k));
    trace_b.emplace_back(0.005 * k - 1.3, 0.3 * std::cos(0.01 * k));
  }
  Overlay overlay;
  if (with_overlay) {
    overlay.polylines.push_back({trace_a, {1, 0.85f, 0.05f, 1}, 2});
    overlay.polylines.push_back({trace_b, {0.1f, 0.9f, 0.9f, 1}, 2});
    OverlayBox box;
    box.p_WC = {2, 0.5, 0.15};
    box.half_size = {0.6, 0.28, 0.08};
    box.rgba = {0.1f, 0.85f, 0.25f, 0.35f};
    overlay.boxes.push_back(box);
    overlay.text_labels = "time\ntracking error\nverdict";
    overlay.text_values = "12.00 s\n4.2 mm\nfeasible";
  }

  const std::string path =
      (std::filesystem::temp_directory_path() / "pathwarp_render_bench.mp4").string();
  std::unique_ptr<VideoWriter> video;
  if (encode) {
    VideoOptions vopt;
    vopt.width = opt.width;
    vopt.height = opt.height;
    video = std::make_unique<VideoWriter>(path, vopt);
  }
  int k = 0;
  for (auto _ : state) {
    // move the vehicle a little so that every frame differs
    scene.d->qpos[0] = 0.002 * (k++ % 500);
    mj_kinematics(scene.m.get(), scene.d.get());
    const std::span<const unsigned char> rgb = renderer.Render(scene.d.get(), overlay);
    if (video) video->AddFrame(rgb);
    benchmark::DoNotOptimize(rgb.data());
  }
  if (video) video->Close();
  std::filesystem::remove(path);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void RenderArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"w", "h", "shadows", "msaa", "overlay", "encode"});
  for (const auto& [w, h] : {std::pair{640, 480}, {1280, 720}}) {
    b->Args({w, h, 0, 0, 0, 0});  // chosen default quality, render + readPixels
    b->Args({w, h, 0, 0, 1, 0});  // with the replay overlay
    b->Args({w, h, 0, 0, 1, 1});  // with the overlay and H.264 encoding
    b->Args({w, h, 1, 0, 0, 0});  // shadows
    b->Args({w, h, 0, 4, 0, 0});  // 4x multisampling
    b->Args({w, h, 1, 4, 0, 0});  // both
    b->Args({w, h, 1, 0, 1, 1});  // shadows, overlay and encoding: RenderOptions' defaults
  }
  b->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
}
BENCHMARK(BM_Render)->Apply(RenderArgs);

}  // namespace
}  // namespace pathwarp
