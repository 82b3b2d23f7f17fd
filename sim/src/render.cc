#include "pathwarp/sim/render.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/sim/mujoco_model.h"

namespace pathwarp {
namespace {

constexpr int kMinSize = 16;
constexpr int kMaxSize = 4096;

// extra scene capacity for MuJoCo's own decorations (sites, lights, ...)
constexpr int kDecorGeoms = 200;

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

}  // namespace

bool RendererOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  for (const auto& [name, value] :
       {std::pair<const char*, int>{"width", width}, {"height", height}}) {
    if (value < kMinSize || value > kMaxSize) {
      return fail(std::string(name) + ": expected " + std::to_string(kMinSize) + ".." +
                  std::to_string(kMaxSize) + " pixels, got " + std::to_string(value));
    }
  }
  if (multisamples != 0 && multisamples != 2 && multisamples != 4 && multisamples != 8) {
    return fail("multisamples: expected 0, 2, 4 or 8, got " + std::to_string(multisamples));
  }
  if (max_overlay_geoms < 0 || max_overlay_geoms > 100000) {
    return fail("max_overlay_geoms: expected 0..100000, got " + std::to_string(max_overlay_geoms));
  }
  if (error) error->clear();
  return true;
}

CameraPose FrameBox(const mjModel* m, const Eigen::AlignedBox3d& box, int width, int height,
                    double azimuth, double elevation, double margin) {
  const double az = azimuth * kPi / 180, el = elevation * kPi / 180;
  // MuJoCo's free camera frame (mjv_updateScene): forward, up, right = forward x up
  const Eigen::Vector3d f(std::cos(az) * std::cos(el), std::sin(az) * std::cos(el), std::sin(el));
  const Eigen::Vector3d u(-std::cos(az) * std::sin(el), -std::sin(az) * std::sin(el), std::cos(el));
  const Eigen::Vector3d r = f.cross(u);
  const double tan_y = std::tan(0.5 * m->vis.global.fovy * kPi / 180) * (1 - 2 * margin);
  const double tan_x = tan_y * width / height;

  // camera at c - d f; a point q (relative to c) is in view when
  // |q.r| <= tan_x (d + q.f) and |q.u| <= tan_y (d + q.f)
  CameraPose pose;
  pose.lookat = box.center();
  pose.azimuth = azimuth;
  pose.elevation = elevation;
  double d = 1e-3;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d q =
        box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)) - pose.lookat;
    d = std::max(d, std::abs(q.dot(r)) / tan_x - q.dot(f));
    d = std::max(d, std::abs(q.dot(u)) / tan_y - q.dot(f));
  }
  pose.distance = d;
  return pose;
}

struct OffscreenRenderer::Impl {
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's default framebuffer (unused for drawing)
  mjvScene scn;
  mjvCamera cam;
  mjvOption vopt;
  mjrContext con;
  bool have_scene = false, have_context = false;
  std::vector<unsigned char> raw;  // bottom row first, as OpenGL reads it
  std::vector<unsigned char> rgb;  // top row first

  void MakeCurrent(int width, int height) {
    if (OSMesaGetCurrentContext() == gl) return;
    if (!OSMesaMakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw std::runtime_error("OSMesa: cannot make the rendering context current");
    }
  }

  ~Impl() {
    if (gl && OSMesaGetCurrentContext() != gl) {
      OSMesaMakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, 1, 1);
    }
    if (have_context) mjr_freeContext(&con);
    if (have_scene) mjv_freeScene(&scn);
    if (gl) OSMesaDestroyContext(gl);
  }
};

OffscreenRenderer::OffscreenRenderer(const mjModel* m, const RendererOptions& opt)
    : m_(m), opt_(opt), impl_(std::make_unique<Impl>()) {
  if (!m) throw std::invalid_argument("OffscreenRenderer: model is null");
  std::string error;
  if (!opt.IsValid(&error)) throw std::invalid_argument("render options: " + error);
  Impl& s = *impl_;

  // software OpenGL context: RGBA, 24-bit depth, 8-bit stencil
  s.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!s.gl) throw std::runtime_error("OSMesa: cannot create an off-screen OpenGL context");
  s.gl_buffer.assign(static_cast<size_t>(opt.width) * opt.height * 4, 0);
  if (!OSMesaMakeCurrent(s.gl, s.gl_buffer.data(), GL_UNSIGNED_BYTE, opt.width, opt.height)) {
    throw std::runtime_error("OSMesa: cannot make the context current on a " +
                             std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                             " buffer");
  }
  GLint max_width = 0, max_height = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_width);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_height);
  if ((max_width > 0 && opt.width > max_width) || (max_height > 0 && opt.height > max_height)) {
    throw std::invalid_argument("render options: " + std::to_string(opt.width) + "x" +
                                std::to_string(opt.height) + " exceeds OSMesa's maximum " +
                                std::to_string(max_width) + "x" + std::to_string(max_height));
  }

  // MuJoCo's context: the off-screen buffer sized to the image, with the
  // chosen multisampling and shadow-map size (set on a copy of the model, as
  // mjr_makeContext reads them from mjModel::vis)
  const MjModelPtr sized(mj_copyModel(nullptr, m));
  if (!sized) throw std::runtime_error("OffscreenRenderer: cannot copy the model");
  sized->vis.global.offwidth = opt.width;
  sized->vis.global.offheight = opt.height;
  sized->vis.quality.offsamples = opt.multisamples;
  sized->vis.quality.shadowsize = opt.shadows ? std::min(m->vis.quality.shadowsize, 2048) : 64;
  const int fontscale = opt.height >= 900   ? mjFONTSCALE_200
                        : opt.height >= 600 ? mjFONTSCALE_150
                                            : mjFONTSCALE_100;
  mjr_defaultContext(&s.con);
  mjr_makeContext(sized.get(), &s.con, fontscale);
  s.have_context = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &s.con);
  if (s.con.currentBuffer != mjFB_OFFSCREEN || s.con.offWidth != opt.width ||
      s.con.offHeight != opt.height) {
    throw std::runtime_error("OffscreenRenderer: MuJoCo's off-screen buffer is not available (" +
                             std::to_string(s.con.offWidth) + "x" +
                             std::to_string(s.con.offHeight) + ")");
  }

  mjv_defaultScene(&s.scn);
  mjv_makeScene(m, &s.scn, m->ngeom + m->nsite + kDecorGeoms + opt.max_overlay_geoms);
  s.have_scene = true;
  s.scn.flags[mjRND_SHADOW] = opt.shadows;
  s.scn.flags[mjRND_REFLECTION] = opt.reflections;
  s.scn.flags[mjRND_SKYBOX] = opt.skybox;
  mjv_defaultOption(&s.vopt);
  mjv_defaultCamera(&s.cam);
  mjv_defaultFreeCamera(m, &s.cam);

  s.raw.resize(static_cast<size_t>(opt.width) * opt.height * 3);
  s.rgb.resize(s.raw.size());
}

OffscreenRenderer::~OffscreenRenderer() = default;

std::vector<std::string> OffscreenRenderer::CameraNames(const mjModel* m) {
  std::vector<std::string> names;
  for (int i = 0; i < m->ncam; ++i) {
    const char* name = mj_id2name(m, mjOBJ_CAMERA, i);
    names.push_back(name ? name : "camera" + std::to_string(i));
  }
  return names;
}

void OffscreenRenderer::SetCamera(const CameraPose& pose) {
  mjvCamera& cam = impl_->cam;
  if (!pose.model_camera.empty()) {
    const int id = mj_name2id(m_, mjOBJ_CAMERA, pose.model_camera.c_str());
    if (id < 0) {
      throw std::invalid_argument("unknown camera '" + pose.model_camera +
                                  "': the model's cameras are " + JoinNames(CameraNames(m_)));
    }
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = id;
    return;
  }
  if (!pose.lookat.allFinite() || !(pose.distance > 0) || !std::isfinite(pose.distance) ||
      !std::isfinite(pose.azimuth) || !std::isfinite(pose.elevation)) {
    throw std::invalid_argument(
        "free camera: expected a finite look-at point and angles and a "
        "positive distance, got distance " +
        std::to_string(pose.distance));
  }
  cam.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) cam.lookat[i] = pose.lookat[i];
  cam.distance = pose.distance;
  cam.azimuth = pose.azimuth;
  cam.elevation = pose.elevation;
}

const mjvScene& OffscreenRenderer::scene() const { return impl_->scn; }

void OffscreenRenderer::AddOverlayGeoms(const Overlay& overlay) {
  mjvScene& scn = impl_->scn;
  const float* eye = scn.camera[0].pos;
  // one decor geom, unlit; translucent ones sorted by camera distance
  const auto add = [&](int type, const mjtNum size[3], const mjtNum pos[3], const mjtNum mat[9],
                       const Rgba& rgba) -> mjvGeom* {
    if (scn.ngeom >= scn.maxgeom) return nullptr;
    mjvGeom* g = scn.geoms + scn.ngeom++;
    mjv_initGeom(g, type, size, pos, mat, rgba.data());
    g->category = mjCAT_DECOR;
    g->objtype = mjOBJ_UNKNOWN;
    g->objid = -1;
    g->segid = -1;
    g->emission = 1;
    g->specular = 0;
    g->reflectance = 0;
    g->transparent = rgba[3] < 1;
    return g;
  };
  const auto set_camdist = [&](mjvGeom* g) {
    const float dx = g->pos[0] - eye[0], dy = g->pos[1] - eye[1], dz = g->pos[2] - eye[2];
    g->camdist = std::sqrt(dx * dx + dy * dy + dz * dz);
  };
  const mjtNum zero[3] = {0, 0, 0};

  // boxes and arrows first: they are few and must not be dropped
  for (const OverlayBox& b : overlay.boxes) {
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    const mjtNum mat[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    const mjtNum size[3] = {b.half_size.x(), b.half_size.y(), b.half_size.z()};
    const mjtNum pos[3] = {b.p_WC.x(), b.p_WC.y(), b.p_WC.z()};
    if (mjvGeom* g = add(mjGEOM_BOX, size, pos, mat, b.rgba)) set_camdist(g);
  }
  for (const OverlayArrow& a : overlay.arrows) {
    if (mjvGeom* g = add(mjGEOM_ARROW, zero, zero, nullptr, a.rgba)) {
      mjv_makeConnector(g, mjGEOM_ARROW, a.radius, a.from.x(), a.from.y(), a.from.z(), a.to.x(),
                        a.to.y(), a.to.z());
      set_camdist(g);
    }
  }

  // polylines: subsample all of them by the same stride to fit the capacity
  size_t segments = 0;
  for (const OverlayPolyline& p : overlay.polylines) {
    if (p.points.size() > 1) segments += p.points.size() - 1;
  }
  const size_t room = static_cast<size_t>(std::max(0, scn.maxgeom - scn.ngeom));
  if (segments == 0 || room == 0) return;
  const size_t stride = (segments + room - 1) / room;
  const double px_scale = opt_.height / 480.0;
  for (const OverlayPolyline& p : overlay.polylines) {
    const size_t n = p.points.size();
    if (n < 2) continue;
    const double width = std::max(1.0, p.width_px * px_scale);
    size_t i = 0;
    while (i + 1 < n) {
      const size_t j = std::min(i + stride, n - 1);
      mjvGeom* g = add(mjGEOM_LINE, zero, zero, nullptr, p.rgba);
      if (!g) return;
      mjv_makeConnector(g, mjGEOM_LINE, width, p.points[i].x(), p.points[i].y(), p.z,
                        p.points[j].x(), p.points[j].y(), p.z);
      set_camdist(g);
      i = j;
    }
  }
}

std::span<const unsigned char> OffscreenRenderer::Render(const mjData* d, const Overlay& overlay) {
  if (!d) throw std::invalid_argument("OffscreenRenderer::Render: data is null");
  Impl& s = *impl_;
  s.MakeCurrent(opt_.width, opt_.height);
  // mjv_updateScene takes a non-const mjData only for perturbations, none here
  mjv_updateScene(m_, const_cast<mjData*>(d), &s.vopt, nullptr, &s.cam, mjCAT_ALL, &s.scn);
  AddOverlayGeoms(overlay);

  const mjrRect viewport = {0, 0, opt_.width, opt_.height};
  mjr_render(viewport, &s.scn, &s.con);
  if (!overlay.text_labels.empty() || !overlay.text_values.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, overlay.text_labels.c_str(),
                overlay.text_values.c_str(), &s.con);
  }
  mjr_readPixels(s.raw.data(), nullptr, viewport, &s.con);

  // OpenGL rows run bottom to top
  const size_t row = static_cast<size_t>(opt_.width) * 3;
  for (int y = 0; y < opt_.height; ++y) {
    std::memcpy(s.rgb.data() + row * y, s.raw.data() + row * (opt_.height - 1 - y), row);
  }
  return s.rgb;
}

}  // namespace pathwarp
