/// sumo::detail::Backend over libsumo: SUMO in this process, headless (the default).
#define SWARMDRIVE_BRIDGE_LIBTRACI 0
#define SWARMDRIVE_BRIDGE_NS libsumo_backend
#include "bridge_api.inc"

namespace swarmdrive::sumo::detail {

std::unique_ptr<Backend> make_libsumo_backend(const Bridge::Options& options) {
  return std::make_unique<libsumo_backend::ApiBackend>(options);
}

std::string libsumo_version() {
  return libsumo_backend::api_sumo_version();
}

}  // namespace swarmdrive::sumo::detail
