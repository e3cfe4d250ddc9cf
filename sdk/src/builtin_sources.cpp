// The SDK's schemes, registered by call rather than by static initialisers so
// that linking the static library never drops them.
#include <mutex>

#include "omniprof/dataset_reader.hpp"
#include "omniprof/frame_source.hpp"
#include "omniprof/sim_source.hpp"

namespace omniprof {

void register_builtin_sources() {
  static std::once_flag once;
  std::call_once(once, [] {
    register_replay_source();
    register_sim_source();
  });
}

}  // namespace omniprof
