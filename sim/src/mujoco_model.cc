#include "pathwarp/sim/mujoco_model.h"

#include <cstring>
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

MjModelPtr Load(const char* filename, const mjVFS* vfs, const std::string& what,
                std::string* warning) {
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
