/// sumo::detail::Backend over libtraci: TraCI to a `sumo` or `sumo-gui` process that the Bridge
/// starts (libsumo's in-process sumo-gui aborts in Simulation::close() with SUMO 1.15).
#define SWARMDRIVE_BRIDGE_LIBTRACI 1
#define SWARMDRIVE_BRIDGE_NS libtraci_backend
#include "bridge_api.inc"

namespace swarmdrive::sumo::detail {

std::unique_ptr<Backend> make_libtraci_backend(const Bridge::Options& options) {
  return std::make_unique<libtraci_backend::ApiBackend>(options);
}

}  // namespace swarmdrive::sumo::detail
