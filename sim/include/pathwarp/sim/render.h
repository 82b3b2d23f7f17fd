// Off-screen rendering of a MuJoCo model with no display and no GPU: an
// OSMesa (software OpenGL) context, MuJoCo's renderer drawing into its
// off-screen framebuffer, and an overlay of lines, boxes, arrows and text
// added to the scene after mjv_updateScene.
#ifndef PATHWARP_SIM_RENDER_H_
#define PATHWARP_SIM_RENDER_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace pathwarp {

using Rgba = std::array<float, 4>;

// A polyline on the ground plane: world (x, y) in m, drawn at height z.
struct OverlayPolyline {
  std::span<const Eigen::Vector2d> points;
  Rgba rgba = {1, 1, 1, 1};
  double width_px = 3;  // line width in pixels at 480 rows; scaled with the image height
  double z = 0.01;      // m, just above the ground so that it is not hidden by it
};

// An oriented box (e.g. a body outline at the goal pose). Translucent when rgba[3] < 1.
struct OverlayBox {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();       // centre, world, m
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  // m
  double yaw = 0;                                       // rad about +z
  Rgba rgba = {1, 1, 1, 1};
};

// An arrow from `from` to `to` (world, m); shaft radius `radius`.
struct OverlayArrow {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
  double radius = 0.01;
  Rgba rgba = {1, 1, 1, 1};
};

// What is drawn over the simulated scene. Views only: the referenced points
// must outlive the Render call. Overlay geoms are emissive (unlit) so that
// their colours stay as given.
struct Overlay {
  std::vector<OverlayPolyline> polylines;
  std::vector<OverlayBox> boxes;
  std::vector<OverlayArrow> arrows;
  // text in the top-left corner (mjr_overlay): labels and values, one line
  // each, separated by '\n'; nothing drawn when both are empty
  std::string text_labels;
  std::string text_values;
};

// Image quality settings of OffscreenRenderer. The defaults are the fastest
// on a software renderer (llvmpipe, 2 cores, 640x480, render + readPixels):
// about 110 frames/s; shadows about 65, 4x multisampling about 50, both
// about 23 (tests/benchmarks/render_bench.cc, docs/performance.md).
struct RendererOptions {
  int width = 640;  // pixels, 16..4096
  int height = 480;
  bool shadows = false;          // shadow mapping (a second render pass per light)
  int multisamples = 0;          // off-screen multisampling: 0 (off), 2, 4 or 8
  bool reflections = false;      // reflective ground (a mirrored render pass)
  bool skybox = true;            // the model's skybox texture, if it has one
  int max_overlay_geoms = 3000;  // scene capacity for overlay geoms; long
                                 // polylines are subsampled to fit

  // True when usable; otherwise false and, when `error` is not null, a
  // message naming the field, the allowed range and the value found.
  bool IsValid(std::string* error = nullptr) const;
};

// A camera: one of the model's cameras, or a free camera (MuJoCo's
// mjCAMERA_FREE: look-at point, distance, azimuth and elevation in degrees).
struct CameraPose {
  std::string model_camera;  // non-empty: this model camera (mjCAMERA_FIXED)
  Eigen::Vector3d lookat = Eigen::Vector3d::Zero();
  double distance = 10;    // m
  double azimuth = 90;     // deg; 90: image up is +y when looking straight down
  double elevation = -90;  // deg; -90: straight down
};

// A free camera with the given azimuth and elevation (deg) and the model's
// vertical field of view, placed so that every corner of `box` (world, m) is
// in view at the aspect ratio width / height, with `margin` (fraction of the
// image) to spare on each side.
CameraPose FrameBox(const mjModel* m, const Eigen::AlignedBox3d& box, int width, int height,
                    double azimuth = 90, double elevation = -90, double margin = 0.04);

// Renders m's scene into an RGB image through OSMesa. Owns the OSMesa
// context and MuJoCo's mjvScene / mjvCamera / mjvOption / mjrContext. One
// renderer per thread at a time: it makes its context current on every
// Render call. `m` must outlive the renderer and keep its structure
// (mjData passed to Render must belong to it).
class OffscreenRenderer {
 public:
  // Throws std::invalid_argument naming the problem when `opt` is invalid or
  // larger than the OpenGL implementation allows, std::runtime_error when the
  // OSMesa context cannot be created.
  OffscreenRenderer(const mjModel* m, const RendererOptions& opt = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Selects the camera used by Render. Throws std::invalid_argument listing
  // the model's camera names when pose.model_camera names none of them.
  void SetCamera(const CameraPose& pose);

  // Renders d's current configuration (kinematics must be up to date, e.g.
  // after mj_forward) with `overlay`; returns the image, height x width x 3
  // bytes, row-major, top row first. The buffer is owned by the renderer
  // and overwritten by the next call. d is not modified.
  std::span<const unsigned char> Render(const mjData* d, const Overlay& overlay = {});

  int width() const { return opt_.width; }
  int height() const { return opt_.height; }
  const RendererOptions& options() const { return opt_; }
  // the scene of the last Render: scene().camera[0] is the OpenGL camera
  // (pose and frustum) MuJoCo rendered with
  const mjvScene& scene() const;

  // names of the model's cameras, in model order
  static std::vector<std::string> CameraNames(const mjModel* m);

 private:
  struct Impl;
  void AddOverlayGeoms(const Overlay& overlay);

  const mjModel* m_;
  RendererOptions opt_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_RENDER_H_
