#include "pathwarp/sim/replay_video.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/planner/format_number.h"
#include "pathwarp/sim/image_io.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/render.h"
#include "pathwarp/sim/video_writer.h"

namespace pathwarp {
namespace {

// overlay colours: planned traces light, driven traces saturated, goal green;
// none of them close to the vehicle's own colours (orange tractor, blue trailers)
constexpr Rgba kPlannedTractor = {1.0f, 0.85f, 0.05f, 1};
constexpr Rgba kPlannedTrailer = {0.1f, 0.9f, 0.9f, 1};
constexpr Rgba kDrivenTractor = {0.9f, 0.0f, 0.6f, 1};
constexpr Rgba kDrivenTrailer = {0.45f, 0.15f, 0.95f, 1};
constexpr Rgba kGoalBox = {0.1f, 0.85f, 0.25f, 0.35f};
constexpr Rgba kGoalArrow = {0.05f, 0.6f, 0.15f, 1};

std::string Stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path;
  return path.substr(0, dot);
}

// the model's name for body b of the vehicle (0: tractor), per mjcf_builder.h
std::string BodyName(size_t b) { return b == 0 ? "tractor" : "trailer" + std::to_string(b); }

// progress on a stream: a bar on a terminal, lines otherwise
class Progress {
 public:
  Progress(ProgressMode mode, std::FILE* stream, int total, const std::string& what)
      : stream_(stream), total_(std::max(total, 1)), what_(what) {
    if (!stream_) mode = ProgressMode::kNone;
    if (mode == ProgressMode::kAuto) {
      mode = isatty(fileno(stream_)) ? ProgressMode::kBar : ProgressMode::kLines;
    }
    mode_ = mode;
    start_ = std::chrono::steady_clock::now();
  }

  void Update(int done) {
    if (mode_ == ProgressMode::kNone) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? done / elapsed : 0;
    const int percent = static_cast<int>(100.0 * done / total_);
    if (mode_ == ProgressMode::kBar) {
      if (done < total_ && std::chrono::duration<double>(now - last_).count() < 0.1) return;
      last_ = now;
      constexpr int kWidth = 30;
      const int filled = kWidth * done / total_;
      std::fprintf(stream_, "\r%s [%s%s] %3d%% %d/%d frames, %.1f frames/s", what_.c_str(),
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(),
                   percent, done, total_, rate);
      if (done >= total_) std::fputc('\n', stream_);
      std::fflush(stream_);
    } else if (percent >= next_percent_ || done >= total_) {
      std::fprintf(stream_, "%s: %d/%d frames (%d%%), %.1f frames/s\n", what_.c_str(), done, total_,
                   percent, rate);
      std::fflush(stream_);
      while (next_percent_ <= percent) next_percent_ += 10;
    }
  }

 private:
  std::FILE* stream_;
  ProgressMode mode_;
  int total_;
  std::string what_;
  int next_percent_ = 10;
  std::chrono::steady_clock::time_point start_, last_;
};

void CheckRecording(const mjModel* m, const ReplayRecording& rec) {
  if (!m) throw std::invalid_argument("render: model is null");
  if (rec.frames.empty()) throw std::invalid_argument("render: the recording has no frames");
  const size_t bodies = rec.frames[0].axles.size();
  for (size_t i = 0; i < rec.frames.size(); ++i) {
    const RecordedFrame& f = rec.frames[i];
    if (f.qpos.size() != static_cast<size_t>(m->nq)) {
      throw std::invalid_argument("render: recording frame " + std::to_string(i) + ": expected " +
                                  std::to_string(m->nq) + " qpos values (the model's nq), got " +
                                  std::to_string(f.qpos.size()));
    }
    if (f.axles.size() != bodies) {
      throw std::invalid_argument("render: recording frame " + std::to_string(i) + ": expected " +
                                  std::to_string(bodies) + " axle positions (as frame 0), got " +
                                  std::to_string(f.axles.size()));
    }
    if (!std::isfinite(f.time_s) || (i > 0 && f.time_s < rec.frames[i - 1].time_s)) {
      throw std::invalid_argument("render: recording frame " + std::to_string(i) +
                                  ": time must be finite and non-decreasing");
    }
  }
}

// the camera names RenderOptions accepts: "top", then the model's
std::vector<std::string> ValidCameras(const mjModel* m) {
  std::vector<std::string> names = {"top"};
  for (const std::string& n : OffscreenRenderer::CameraNames(m)) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  }
  return names;
}

void CheckOptions(const mjModel* m, const ReplayRecording& rec, const RenderOptions& opt) {
  std::string error;
  if (!opt.IsValid(&error)) throw std::invalid_argument("render options: " + error);
  const std::vector<std::string> cameras = ValidCameras(m);
  if (std::find(cameras.begin(), cameras.end(), opt.camera) == cameras.end()) {
    std::string list;
    for (const std::string& c : cameras) list += (list.empty() ? "" : ", ") + c;
    throw std::invalid_argument("render options: unknown camera '" + opt.camera +
                                "': expected one of " + list);
  }
  const double t0 = rec.frames.front().time_s, t1 = rec.frames.back().time_s;
  const double slack = 0.5 / (opt.fps > 0 ? opt.fps : std::max(rec.fps, 1.0));
  for (const double t : opt.snapshot_times_s) {
    if (!(t >= t0 - slack && t <= t1 + slack)) {
      throw std::invalid_argument("render options: snapshot time " + FormatNumber(t, "%g") +
                                  " s is outside the recording (" + FormatNumber(t0, "%g") +
                                  " to " + FormatNumber(t1, "%g") + " s)");
    }
  }
}

// the recording drawn frame by frame: data, renderer, overlay
class ReplayPainter {
 public:
  ReplayPainter(const mjModel* m, const ReplayRecording& rec, const RenderOptions& opt)
      : m_(m), rec_(rec), data_(MakeData(m)), renderer_(m, MakeRendererOptions(opt)) {
    PrepareTraces();
    PrepareGoal();
    if (opt.camera == "top") {
      renderer_.SetCamera(
          FrameBox(m, SweptBox(), opt.width, opt.height, 90, opt.top_elevation_deg, 0.03));
    } else {
      CameraPose pose;
      pose.model_camera = opt.camera;
      renderer_.SetCamera(pose);
    }
  }

  // index of the recorded frame nearest to time t
  size_t FrameAt(double t) const {
    const auto& f = rec_.frames;
    const auto it = std::lower_bound(f.begin(), f.end(), t,
                                     [](const RecordedFrame& a, double v) { return a.time_s < v; });
    if (it == f.begin()) return 0;
    if (it == f.end()) return f.size() - 1;
    const size_t i = static_cast<size_t>(it - f.begin());
    return (it->time_s - t) < (t - f[i - 1].time_s) ? i : i - 1;
  }

  std::span<const unsigned char> Render(size_t i) {
    const RecordedFrame& f = rec_.frames[i];
    SetPose(i);
    mj_forward(m_, data_.get());

    overlay_.polylines.clear();
    for (size_t b = 0; b < planned_.size(); ++b) {
      overlay_.polylines.push_back(
          {planned_[b], b == 0 ? kPlannedTractor : kPlannedTrailer, 2.0, 0.006 + 0.001 * b});
    }
    for (size_t b = 0; b < driven_.size(); ++b) {
      // decimated points up to frame i, then frame i's own point
      std::vector<Eigen::Vector2d>& scratch = scratch_[b];
      scratch.clear();
      for (size_t k = 0; k < driven_[b].size() && driven_index_[b][k] <= i; ++k) {
        scratch.push_back(driven_[b][k]);
      }
      scratch.push_back(f.axles[b]);
      overlay_.polylines.push_back(
          {scratch, b == 0 ? kDrivenTractor : kDrivenTrailer, 3.5, 0.012 + 0.001 * b});
    }
    overlay_.text_labels = "time\ntracking error\nverdict";
    overlay_.text_values = FormatNumber(f.time_s, "%.2f") + " s\n" +
                           FormatNumber(1000 * f.position_error_m, "%.1f") + " mm\n" +
                           (rec_.verdict.empty() ? "-" : rec_.verdict);
    return renderer_.Render(data_.get(), overlay_);
  }

  int width() const { return renderer_.width(); }
  int height() const { return renderer_.height(); }

 private:
  static RendererOptions MakeRendererOptions(const RenderOptions& opt) {
    RendererOptions r;
    r.width = opt.width;
    r.height = opt.height;
    r.shadows = opt.shadows;
    r.multisamples = opt.multisamples;
    r.reflections = opt.reflections;
    return r;
  }

  void SetPose(size_t i) {
    const std::vector<double>& q = rec_.frames[i].qpos;
    std::copy(q.begin(), q.end(), data_->qpos);
  }

  // a minimum spacing between trace points: fine enough to look smooth
  double Spacing() const {
    Eigen::AlignedBox2d box;
    for (const auto& trace : rec_.planned_axle_traces) {
      for (const Eigen::Vector2d& p : trace) box.extend(p);
    }
    for (const RecordedFrame& f : rec_.frames) {
      for (const Eigen::Vector2d& p : f.axles) box.extend(p);
    }
    return box.isEmpty() ? 0.0 : 0.002 * box.sizes().maxCoeff();
  }

  void PrepareTraces() {
    const double spacing = Spacing();
    for (const auto& trace : rec_.planned_axle_traces) {
      std::vector<Eigen::Vector2d> kept;
      for (size_t k = 0; k < trace.size(); ++k) {
        if (kept.empty() || k + 1 == trace.size() || (trace[k] - kept.back()).norm() >= spacing) {
          kept.push_back(trace[k]);
        }
      }
      planned_.push_back(std::move(kept));
    }
    const size_t bodies = rec_.frames[0].axles.size();
    driven_.resize(bodies);
    driven_index_.resize(bodies);
    scratch_.resize(bodies);
    for (size_t b = 0; b < bodies; ++b) {
      for (size_t i = 0; i < rec_.frames.size(); ++i) {
        const Eigen::Vector2d& p = rec_.frames[i].axles[b];
        if (driven_[b].empty() || (p - driven_[b].back()).norm() >= spacing) {
          driven_[b].push_back(p);
          driven_index_[b].push_back(i);
        }
      }
      scratch_[b].reserve(driven_[b].size() + 1);
    }
  }

  // a translucent copy of each chassis at its goal pose, and a heading arrow
  void PrepareGoal() {
    SetPose(0);
    mj_kinematics(m_, data_.get());
    for (size_t b = 0; b < rec_.goal_axles.size(); ++b) {
      const Eigen::Vector3d& goal = rec_.goal_axles[b];
      const double c = std::cos(goal.z()), s = std::sin(goal.z());
      const int body = mj_name2id(m_, mjOBJ_BODY, BodyName(b).c_str());
      const int geom = mj_name2id(m_, mjOBJ_GEOM, (BodyName(b) + "_chassis").c_str());
      const double axle_z = body >= 0 ? data_->xpos[3 * body + 2] : 0.0;
      double length = 0.5, top = 0.1;
      if (geom >= 0 && m_->geom_type[geom] == mjGEOM_BOX) {
        const mjtNum* p = m_->geom_pos + 3 * geom;
        const mjtNum* h = m_->geom_size + 3 * geom;
        OverlayBox box;
        box.p_WC = {goal.x() + c * p[0] - s * p[1], goal.y() + s * p[0] + c * p[1], axle_z + p[2]};
        box.half_size = Eigen::Vector3d(h[0], h[1], h[2]) * 1.02;
        box.yaw = goal.z();
        box.rgba = kGoalBox;
        overlay_.boxes.push_back(box);
        length = 2 * h[0];
        top = axle_z + p[2] + 1.02 * h[2];
      }
      OverlayArrow arrow;
      arrow.from = {goal.x(), goal.y(), top + 0.01};
      arrow.to = arrow.from + 0.5 * length * Eigen::Vector3d(c, s, 0);
      arrow.radius = 0.02 * length;
      arrow.rgba = kGoalArrow;
      overlay_.arrows.push_back(arrow);
    }
  }

  // everything the top camera must show: the vehicle in every recorded
  // frame, the planned traces and the goal; and the obstacles, clipped to
  // that region grown by half its size so that a long dock does not shrink
  // the vehicle to a few pixels (as the plan figures do)
  Eigen::AlignedBox3d SweptBox() {
    // boxes exactly (their corners), other geoms by their bounding spheres
    const auto extend_geom = [&](int g, Eigen::AlignedBox3d* box) {
      const Eigen::Vector3d c(data_->geom_xpos[3 * g], data_->geom_xpos[3 * g + 1],
                              data_->geom_xpos[3 * g + 2]);
      if (m_->geom_type[g] == mjGEOM_BOX) {
        const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(data_->geom_xmat +
                                                                               9 * g);
        const Eigen::Map<const Eigen::Vector3d> half(m_->geom_size + 3 * g);
        for (int i = 0; i < 8; ++i) {
          const Eigen::Vector3d corner((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(),
                                       (i & 4 ? 1 : -1) * half.z());
          box->extend(c + R * corner);
        }
        return;
      }
      if (m_->geom_type[g] == mjGEOM_MESH && m_->geom_dataid[g] >= 0) {
        // meshes (the convex parts of obstacles) by their vertices
        const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(data_->geom_xmat +
                                                                               9 * g);
        const int mesh = m_->geom_dataid[g];
        for (int v = 0; v < m_->mesh_vertnum[mesh]; ++v) {
          const float* p = m_->mesh_vert + 3 * (m_->mesh_vertadr[mesh] + v);
          box->extend(c + R * Eigen::Vector3d(p[0], p[1], p[2]));
        }
        return;
      }
      box->extend(c - Eigen::Vector3d::Constant(m_->geom_rbound[g]));
      box->extend(c + Eigen::Vector3d::Constant(m_->geom_rbound[g]));
    };
    Eigen::AlignedBox3d box;
    for (size_t i = 0; i < rec_.frames.size(); ++i) {
      SetPose(i);
      mj_kinematics(m_, data_.get());
      for (int g = 0; g < m_->ngeom; ++g) {
        if (m_->geom_bodyid[g] != 0) extend_geom(g, &box);
      }
    }
    for (const auto& trace : planned_) {
      for (const Eigen::Vector2d& p : trace) box.extend(Eigen::Vector3d(p.x(), p.y(), 0));
    }
    for (const OverlayBox& b : overlay_.boxes) {
      const double r = b.half_size.head<2>().norm();
      box.extend(b.p_WC + Eigen::Vector3d(r, r, b.half_size.z()));
      box.extend(b.p_WC - Eigen::Vector3d(r, r, b.half_size.z()));
    }
    SetPose(0);
    mj_kinematics(m_, data_.get());
    Eigen::AlignedBox3d region = box;
    if (!box.isEmpty()) {
      const Eigen::Vector3d grow(0.5 * box.sizes().x(), 0.5 * box.sizes().y(), 1e9);
      region = Eigen::AlignedBox3d(box.min() - grow, box.max() + grow);
    }
    for (int g = 0; g < m_->ngeom; ++g) {
      if (m_->geom_bodyid[g] != 0 || m_->geom_type[g] == mjGEOM_PLANE) continue;
      Eigen::AlignedBox3d obstacle;
      extend_geom(g, &obstacle);
      box.extend(box.isEmpty() ? obstacle : obstacle.intersection(region));
    }
    box.min().z() = std::max(0.0, box.min().z());
    return box;
  }

  const mjModel* m_;
  const ReplayRecording& rec_;
  MjDataPtr data_;
  OffscreenRenderer renderer_;
  Overlay overlay_;
  std::vector<std::vector<Eigen::Vector2d>> planned_;  // decimated
  std::vector<std::vector<Eigen::Vector2d>> driven_;   // decimated, all frames
  std::vector<std::vector<size_t>> driven_index_;      // frame of each driven point
  std::vector<std::vector<Eigen::Vector2d>> scratch_;  // driven so far, per body
};

}  // namespace

bool RenderOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (std::string e = ValidateVideoSize(width, height); !e.empty()) return fail(e);
  if (fps < 0 || fps > 240) return fail("fps: expected 1..240 (or 0), got " + std::to_string(fps));
  if (multisamples != 0 && multisamples != 2 && multisamples != 4 && multisamples != 8) {
    return fail("multisamples: expected 0, 2, 4 or 8, got " + std::to_string(multisamples));
  }
  if (!(top_elevation_deg >= -90 && top_elevation_deg <= -10)) {
    return fail("top_elevation_deg: expected -90..-10, got " +
                FormatNumber(top_elevation_deg, "%g"));
  }
  for (const double t : snapshot_times_s) {
    if (!std::isfinite(t)) return fail("snapshot_times_s: expected finite times");
  }
  if (error) error->clear();
  return true;
}

std::pair<int, int> ParseImageSize(const std::string& text) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0) {
    throw std::invalid_argument("size '" + text + "': expected WIDTHxHEIGHT, e.g. 1280x720");
  }
  return {w, h};
}

void RenderReplayVideo(const mjModel* m, const ReplayRecording& rec, const RenderOptions& opt,
                       const std::string& mp4_path) {
  CheckRecording(m, rec);
  CheckOptions(m, rec, opt);
  ReplayPainter painter(m, rec, opt);

  // output frames at the video rate, each the nearest recorded frame
  const int fps = opt.fps > 0 ? opt.fps : std::max(1, static_cast<int>(std::lround(rec.fps)));
  const double t0 = rec.frames.front().time_s;
  const double duration = rec.frames.back().time_s - t0;
  const int count = static_cast<int>(std::floor(duration * fps + 1e-6)) + 1;

  VideoOptions vopt;
  vopt.width = opt.width;
  vopt.height = opt.height;
  vopt.fps = fps;
  VideoWriter video(mp4_path, vopt);

  // stills are kept in memory and written once the video is complete
  struct Still {
    std::string path;
    size_t frame;
    std::vector<unsigned char> rgb;
  };
  std::vector<Still> stills;
  const std::string prefix = opt.snapshot_prefix.empty() ? Stem(mp4_path) : opt.snapshot_prefix;
  for (const double t : opt.snapshot_times_s) {
    stills.push_back({prefix + "_t" + FormatNumber(t, "%.2f") + "s.png", painter.FrameAt(t), {}});
  }
  if (opt.final_still) {
    stills.push_back(
        {opt.final_still_path.empty() ? Stem(mp4_path) + "_final.png" : opt.final_still_path,
         rec.frames.size() - 1,
         {}});
  }

  Progress progress(opt.progress, opt.progress_stream, count, "render " + mp4_path);
  size_t last_frame = static_cast<size_t>(-1);
  std::span<const unsigned char> rgb;
  for (int k = 0; k < count; ++k) {
    const size_t i = painter.FrameAt(t0 + static_cast<double>(k) / fps);
    if (i != last_frame) rgb = painter.Render(i);
    last_frame = i;
    video.AddFrame(rgb);
    for (Still& s : stills) {
      if (s.frame == i && s.rgb.empty()) s.rgb.assign(rgb.begin(), rgb.end());
    }
    progress.Update(k + 1);
  }
  // stills of frames the video rate skipped
  for (Still& s : stills) {
    if (s.rgb.empty()) {
      rgb = painter.Render(s.frame);
      s.rgb.assign(rgb.begin(), rgb.end());
    }
  }
  video.Close();
  for (const Still& s : stills) WritePng(s.path, opt.width, opt.height, s.rgb);
}

void RenderStill(const mjModel* m, const ReplayRecording& rec, double time_s,
                 const RenderOptions& opt, const std::string& png_path) {
  CheckRecording(m, rec);
  RenderOptions o = opt;
  o.snapshot_times_s.clear();
  CheckOptions(m, rec, o);
  if (!std::isfinite(time_s)) throw std::invalid_argument("RenderStill: time is not finite");
  ReplayPainter painter(m, rec, o);
  const std::span<const unsigned char> rgb = painter.Render(painter.FrameAt(time_s));
  WritePng(png_path, o.width, o.height, rgb);
}

}  // namespace pathwarp
