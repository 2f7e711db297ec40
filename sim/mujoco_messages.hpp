// MuJoCo's warnings and errors through the library instead of MuJoCo's defaults, which append to
// MUJOCO_LOG.TXT in the current directory, print to stdout and, for an error, call exit(). Private to sim/.
//
// The handlers are process-wide (mju_user_warning / mju_user_error); a warning goes to the sink that the
// calling thread has set around its MuJoCo calls (MujocoMessageScope: a plant's step, reset, load), an error
// becomes a SimError thrown from the handler (MuJoCo, built with unwind tables, lets it pass through its C
// frames; what MuJoCo was doing is abandoned, so the caller treats its mjData as spoilt).
#pragma once

#include <cstddef>
#include <cstdint>

namespace compliant {

// Where one plant's MuJoCo warnings go: counted, the last one's text kept. Written only by the thread that
// has it in a MujocoMessageScope; no allocation.
struct MujocoMessages {
  std::uint64_t warnings = 0;  // MuJoCo warning messages so far
  char last[256] = "";         // the last one, truncated
};

// Installs the handlers once (thread-safe, idempotent), where the application has set none. Called before the
// plant first touches MuJoCo.
void installMujocoMessageHandlers();

// Warnings raised on threads without a sink (MuJoCo called outside a plant, e.g. by the renderer): counted.
std::uint64_t unattributedMujocoWarnings();

// Routes the calling thread's MuJoCo warnings to `sink` for the scope's lifetime (nests; real-time safe).
class MujocoMessageScope {
 public:
  explicit MujocoMessageScope(MujocoMessages* sink);
  ~MujocoMessageScope();
  MujocoMessageScope(const MujocoMessageScope&) = delete;
  MujocoMessageScope& operator=(const MujocoMessageScope&) = delete;

 private:
  MujocoMessages* previous_;
};

}  // namespace compliant
