// When the engine's loops run in parallel. Below this many items a parallel loop costs more in
// thread start and barrier than it saves (and waits badly for a descheduled thread on a busy
// machine), so it runs on one thread. Results are the same either way.
#pragma once

namespace vf::dem {

constexpr int kMinParallelItems = 1024;

}  // namespace vf::dem
