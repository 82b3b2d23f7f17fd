// Owning handles for MuJoCo's mjModel / mjData and loading models from text
// held in memory (through MuJoCo's virtual file system), so that no caller
// has to write a temporary file or call mj_delete* by hand.
#ifndef PATHWARP_SIM_MUJOCO_MODEL_H_
#define PATHWARP_SIM_MUJOCO_MODEL_H_

#include <mujoco/mujoco.h>

#include <map>
#include <memory>
#include <string>

namespace pathwarp {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// A warning handler for ScopedMujocoWarningHandler: "MuJoCo warning: ..." on
// stderr, one message at a time from any thread. (MuJoCo's default prints to
// stdout and appends to MUJOCO_LOG.TXT in the working directory; the replay
// counts warnings per mjData and reports them itself.)
void MujocoWarningToStderr(const char* message);

// Installs `handler` as MuJoCo's process-wide warning hook
// (mju_user_warning) for the object's lifetime and restores the hook it
// found on destruction. Scopes nest (innermost wins); make and destroy them
// on one thread, in main or a test's set-up, never in worker threads.
class ScopedMujocoWarningHandler {
 public:
  explicit ScopedMujocoWarningHandler(void (*handler)(const char*)) : previous_(mju_user_warning) {
    mju_user_warning = handler;
  }
  ~ScopedMujocoWarningHandler() { mju_user_warning = previous_; }
  ScopedMujocoWarningHandler(const ScopedMujocoWarningHandler&) = delete;
  ScopedMujocoWarningHandler& operator=(const ScopedMujocoWarningHandler&) = delete;

 private:
  void (*previous_)(const char*);
};

// Compiles the MJCF document `xml` (never null on return). Files it refers to
// (meshes, textures, included XML) are looked up by file name in `assets`
// (file name -> contents) first and then on disk relative to the working
// directory. Throws std::runtime_error with MuJoCo's message on failure.
// When `warning` is not null it receives the compiler's warning text ("" when
// there is none); without it, a warning is also an error.
MjModelPtr LoadModelFromString(const std::string& xml,
                               const std::map<std::string, std::string>& assets = {},
                               std::string* warning = nullptr);

// As LoadModelFromString, for an MJCF file on disk (relative file references
// resolve against its folder, as in mujoco-compile).
MjModelPtr LoadModelFromFile(const std::string& path, std::string* warning = nullptr);

// A fresh mjData for m (never null); throws std::runtime_error on failure.
MjDataPtr MakeData(const mjModel* m);

// MuJoCo's contact filter (mjcb_contactfilter) with an exact cull in front of
// the narrow phase: MuJoCo 2.2.2 tests geom pairs by bounding spheres only,
// which for long obstacle walls passes nearly every vehicle geom on to the
// convex (MPR) solver every step. This filter applies MuJoCo's own rules
// (contype/conaffinity, same weld body, parent filter) and then rejects a
// pair whose oriented bounding boxes, grown by the contact margin, are apart
// (or whose box lies above a plane it is paired with): such a pair cannot
// touch, so the contacts, and the simulation, are bit for bit those without
// the filter, only found faster. Returns 1 to drop the pair. Installed process-wide once by
// InstallContactFilter (every model loaded by LoadModelFromString / LoadModelFromFile installs it).
int ExactBoxContactFilter(const mjModel* m, mjData* d, int geom1, int geom2);
void InstallContactFilter();

// Id of the named object of type `type` (mjOBJ_BODY, mjOBJ_JOINT, ...);
// throws std::invalid_argument naming the object when the model has none.
int RequireId(const mjModel* m, mjtObj type, const std::string& name);

// "" when MuJoCo raised no warning on d since it was made or reset; otherwise
// one line listing each raised warning, how often, and its last info, e.g.
// "MuJoCo warnings: bad qacc x3 (last info 12)". Instabilities (NaN or huge
// accelerations) show up here as bad qpos/qvel/qacc.
std::string DescribeWarnings(const mjData* d);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_MUJOCO_MODEL_H_
