#include "pathwarp/sim/mujoco_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

namespace pathwarp {
namespace {

constexpr char kModelFileName[] = "pathwarp_model.xml";

// owns an mjVFS (about 2 MB, so on the heap) and frees its files
class Vfs {
 public:
  Vfs() : vfs_(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs_.get()); }
  ~Vfs() { mj_deleteVFS(vfs_.get()); }
  Vfs(const Vfs&) = delete;
  Vfs& operator=(const Vfs&) = delete;

  void Add(const std::string& name, const std::string& contents) {
    if (name.size() >= mjMAXVFSNAME) {
      throw std::runtime_error("MuJoCo VFS: file name too long: " + name);
    }
    // an empty file is stored as one zero byte (MuJoCo rejects size 0)
    const int size = contents.empty() ? 1 : static_cast<int>(contents.size());
    const int status = mj_makeEmptyFileVFS(vfs_.get(), name.c_str(), size);
    if (status == 1) throw std::runtime_error("MuJoCo VFS: full, cannot add " + name);
    if (status == 2) throw std::runtime_error("MuJoCo VFS: repeated file name " + name);
    if (status != 0) throw std::runtime_error("MuJoCo VFS: cannot add " + name);
    const int i = mj_findFileVFS(vfs_.get(), name.c_str());
    std::memset(vfs_->filedata[i], 0, size);
    std::memcpy(vfs_->filedata[i], contents.data(), contents.size());
  }

  const mjVFS* get() const { return vfs_.get(); }

 private:
  std::unique_ptr<mjVFS> vfs_;
};

// a box that holds a geom, in the geom's frame: centre and half sizes
struct Box {
  mjtNum center[3] = {0, 0, 0};
  mjtNum half[3] = {0, 0, 0};
};

// a box about the geom's origin that holds the geom (`tight`: a mesh's box
// from its vertices instead); false for planes and height fields
bool LocalBox(const mjModel* m, int g, bool tight, Box* box) {
  const mjtNum* size = m->geom_size + 3 * g;
  mjtNum* half = box->half;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      half[0] = half[1] = half[2] = size[0];
      return true;
    case mjGEOM_CAPSULE:
      half[0] = half[1] = size[0];
      half[2] = size[0] + size[1];
      return true;
    case mjGEOM_CYLINDER:
      half[0] = half[1] = size[0];
      half[2] = size[1];
      return true;
    case mjGEOM_MESH:
      // MuJoCo collides the convex hull of the vertices (geom frame)
      if (tight && m->geom_dataid[g] >= 0 && m->mesh_vertnum[m->geom_dataid[g]] > 0) {
        const int mesh = m->geom_dataid[g];
        const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
        mjtNum lo[3] = {v[0], v[1], v[2]}, hi[3] = {v[0], v[1], v[2]};
        for (int i = 1; i < m->mesh_vertnum[mesh]; ++i) {
          for (int k = 0; k < 3; ++k) {
            lo[k] = std::min<mjtNum>(lo[k], v[3 * i + k]);
            hi[k] = std::max<mjtNum>(hi[k], v[3 * i + k]);
          }
        }
        for (int k = 0; k < 3; ++k) {
          box->center[k] = 0.5 * (lo[k] + hi[k]);
          half[k] = 0.5 * (hi[k] - lo[k]);
        }
        return true;
      }
      // otherwise its size: the compiler sizes a mesh geom by the largest
      // |coordinate| of its vertices along each axis of the geom frame
      // (ContactFilter.MeshGeomSizeBoundsItsVertices checks it)
      [[fallthrough]];
    case mjGEOM_ELLIPSOID:
    case mjGEOM_BOX:
      std::copy(size, size + 3, half);
      return true;
    default:
      return false;
  }
}

// true when the boxes b1 of geom g1 and b2 of g2, each grown by `grow`, have
// a separating axis (Gottschalk et al.: the 3 + 3 face normals and the 9 edge
// cross products)
bool Apart(const mjData* d, int g1, const Box& b1, int g2, const Box& b2, mjtNum grow) {
  mjtNum h1[3], h2[3];
  for (int k = 0; k < 3; ++k) {
    h1[k] = b1.half[k] + grow;
    h2[k] = b2.half[k] + grow;
  }
  const mjtNum* R1 = d->geom_xmat + 9 * g1;  // row-major; column k = local axis k
  const mjtNum* R2 = d->geom_xmat + 9 * g2;
  mjtNum c1[3], c2[3], dw[3];
  mju_rotVecMat(c1, b1.center, R1);
  mju_rotVecMat(c2, b2.center, R2);
  for (int k = 0; k < 3; ++k) {
    dw[k] = d->geom_xpos[3 * g2 + k] + c2[k] - d->geom_xpos[3 * g1 + k] - c1[k];
  }
  // R[i][j] = axis i of box 1 . axis j of box 2; t = centre offset in box 1's axes
  mjtNum R[3][3], A[3][3], t[3];
  for (int i = 0; i < 3; ++i) {
    t[i] = dw[0] * R1[i] + dw[1] * R1[3 + i] + dw[2] * R1[6 + i];
    for (int j = 0; j < 3; ++j) {
      R[i][j] = R1[i] * R2[j] + R1[3 + i] * R2[3 + j] + R1[6 + i] * R2[6 + j];
      A[i][j] = std::abs(R[i][j]) + 1e-9;  // parallel edges: no false separation
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > h1[i] + h2[0] * A[i][0] + h2[1] * A[i][1] + h2[2] * A[i][2]) return true;
  }
  for (int j = 0; j < 3; ++j) {
    const mjtNum proj = t[0] * R[0][j] + t[1] * R[1][j] + t[2] * R[2][j];
    if (std::abs(proj) > h1[0] * A[0][j] + h1[1] * A[1][j] + h1[2] * A[2][j] + h2[j]) return true;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const mjtNum dist = std::abs(t[i2] * R[i1][j] - t[i1] * R[i2][j]);
      const mjtNum r1 = h1[i1] * A[i2][j] + h1[i2] * A[i1][j];
      const mjtNum r2 = h2[j1] * A[i][j2] + h2[j2] * A[i][j1];
      if (dist > r1 + r2) return true;
    }
  }
  return false;
}

// true when geom g's box lies above the plane geom p by more than `grow`
bool AbovePlane(const mjModel* m, const mjData* d, int p, int g, mjtNum grow) {
  Box box;
  if (!LocalBox(m, g, false, &box)) return false;
  const mjtNum* P = d->geom_xmat + 9 * p;
  const mjtNum normal[3] = {P[2], P[5], P[8]};  // the plane's local z
  const mjtNum* R = d->geom_xmat + 9 * g;
  mjtNum height = 0, reach = 0;
  for (int k = 0; k < 3; ++k) {
    height += normal[k] * (d->geom_xpos[3 * g + k] - d->geom_xpos[3 * p + k]);
    reach += box.half[k] * std::abs(normal[0] * R[k] + normal[1] * R[3 + k] + normal[2] * R[6 + k]);
  }
  return height - reach > grow;
}

// true when the two geoms cannot be within `grow` of each other
bool GeomsApart(const mjModel* m, const mjData* d, int g1, int g2, mjtNum grow) {
  if (m->geom_type[g1] == mjGEOM_PLANE) return AbovePlane(m, d, g1, g2, grow);
  if (m->geom_type[g2] == mjGEOM_PLANE) return AbovePlane(m, d, g2, g1, grow);
  Box b1, b2;
  if (!LocalBox(m, g1, false, &b1) || !LocalBox(m, g2, false, &b2)) return false;
  if (Apart(d, g1, b1, g2, b2, grow)) return true;
  // a mesh's box about its origin can be loose: retry with its vertices' box
  const bool mesh1 = m->geom_type[g1] == mjGEOM_MESH, mesh2 = m->geom_type[g2] == mjGEOM_MESH;
  if (!mesh1 && !mesh2) return false;
  if (mesh1) LocalBox(m, g1, true, &b1);
  if (mesh2) LocalBox(m, g2, true, &b2);
  return Apart(d, g1, b1, g2, b2, grow);
}

MjModelPtr Load(const char* filename, const mjVFS* vfs, const std::string& what,
                std::string* warning) {
  InstallContactFilter();
  char error[1024] = "";
  MjModelPtr m(mj_loadXML(filename, vfs, error, sizeof(error)));
  if (!m) {
    throw std::runtime_error("MuJoCo could not load " + what + ": " +
                             (error[0] ? std::string(error) : std::string("unknown error")));
  }
  if (warning) {
    *warning = error;
  } else if (error[0]) {
    throw std::runtime_error("MuJoCo warning while loading " + what + ": " + error);
  }
  return m;
}

}  // namespace

void MujocoWarningToStderr(const char* message) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  std::fprintf(stderr, "MuJoCo warning: %s\n", message);
}

int ExactBoxContactFilter(const mjModel* m, mjData* d, int g1, int g2) {
  // MuJoCo's built-in filter (mj_contactFilter): bitmasks, weld, parent
  if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) &&
      !(m->geom_contype[g2] & m->geom_conaffinity[g1])) {
    return 1;
  }
  const int weld1 = m->body_weldid[m->geom_bodyid[g1]];
  const int weld2 = m->body_weldid[m->geom_bodyid[g2]];
  if (weld1 == weld2) return 1;
  const int parent1 = m->body_weldid[m->body_parentid[weld1]];
  const int parent2 = m->body_weldid[m->body_parentid[weld2]];
  const bool filterparent = !(m->opt.disableflags & mjDSBL_FILTERPARENT) && weld1 && weld2;
  if (filterparent && (weld1 == parent2 || weld2 == parent1)) return 1;
  // the margin MuJoCo will use (mj_assignMargin), plus rounding slack
  mjtNum margin = std::max(m->geom_margin[g1], m->geom_margin[g2]);
  if (m->opt.enableflags & mjENBL_OVERRIDE) margin = std::max(margin, m->opt.o_margin);
  return GeomsApart(m, d, g1, g2, margin + 1e-6) ? 1 : 0;
}

void InstallContactFilter() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!mjcb_contactfilter) mjcb_contactfilter = ExactBoxContactFilter;
  });
}

MjModelPtr LoadModelFromString(const std::string& xml,
                               const std::map<std::string, std::string>& assets,
                               std::string* warning) {
  if (xml.empty()) throw std::runtime_error("MuJoCo could not load model: empty XML text");
  Vfs vfs;
  for (const auto& [name, contents] : assets) vfs.Add(name, contents);
  vfs.Add(kModelFileName, xml);
  return Load(kModelFileName, vfs.get(), "model from memory", warning);
}

MjModelPtr LoadModelFromFile(const std::string& path, std::string* warning) {
  return Load(path.c_str(), nullptr, path, warning);
}

MjDataPtr MakeData(const mjModel* m) {
  if (!m) throw std::invalid_argument("MakeData: null model");
  MjDataPtr d(mj_makeData(m));
  if (!d) throw std::runtime_error("MuJoCo could not allocate mjData");
  return d;
}

int RequireId(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    const char* kind = type == mjOBJ_BODY       ? "body"
                       : type == mjOBJ_JOINT    ? "joint"
                       : type == mjOBJ_GEOM     ? "geom"
                       : type == mjOBJ_ACTUATOR ? "actuator"
                       : type == mjOBJ_SITE     ? "site"
                       : type == mjOBJ_MESH     ? "mesh"
                                                : "object";
    throw std::invalid_argument(std::string("MuJoCo model has no ") + kind + " named '" + name +
                                "'");
  }
  return id;
}

std::string DescribeWarnings(const mjData* d) {
  static constexpr const char* kNames[mjNWARNING] = {"near-singular inertia",
                                                     "contact list full",
                                                     "constraint list full",
                                                     "visual geom list full",
                                                     "bad qpos",
                                                     "bad qvel",
                                                     "bad qacc",
                                                     "bad ctrl"};
  std::string text;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number == 0) continue;
    text += text.empty() ? "MuJoCo warnings: " : ", ";
    text += std::string(kNames[i]) + " x" + std::to_string(d->warning[i].number) + " (last info " +
            std::to_string(d->warning[i].lastinfo) + ")";
  }
  return text;
}

}  // namespace pathwarp
