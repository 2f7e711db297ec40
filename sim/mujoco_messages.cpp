// MuJoCo's warnings and errors into the plant's reporting (mujoco_messages.hpp).
#include "mujoco_messages.hpp"

#include <mujoco/mujoco.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <string>

#include "compliant/sim/mujoco_plant.hpp"

namespace compliant {
namespace {

thread_local MujocoMessages* t_sink = nullptr;
std::atomic<std::uint64_t> g_unattributed{0};

void onWarning(const char* msg) {
  MujocoMessages* sink = t_sink;
  if (sink == nullptr) {
    g_unattributed.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  ++sink->warnings;
  std::strncpy(sink->last, msg != nullptr ? msg : "", sizeof(sink->last) - 1);
  sink->last[sizeof(sink->last) - 1] = '\0';
}

// MuJoCo's errors do not return (its default handler exits): the exception unwinds out of MuJoCo.
[[noreturn]] void onError(const char* msg) { throw SimError(std::string("MuJoCo error: ") + (msg ? msg : "")); }

}  // namespace

void installMujocoMessageHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {  // an application's own handlers, set before the first plant, stay
    if (mju_user_warning == nullptr) mju_user_warning = onWarning;
    if (mju_user_error == nullptr) mju_user_error = onError;
  });
}

std::uint64_t unattributedMujocoWarnings() { return g_unattributed.load(std::memory_order_relaxed); }

MujocoMessageScope::MujocoMessageScope(MujocoMessages* sink) : previous_(t_sink) { t_sink = sink; }
MujocoMessageScope::~MujocoMessageScope() { t_sink = previous_; }

}  // namespace compliant
