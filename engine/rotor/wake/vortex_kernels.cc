// Validation of the vortex core options (the kernels themselves are inline in the header).
#include "engine/rotor/wake/vortex_kernels.h"

#include <sstream>

#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

bool VortexCore::IsValid(std::string* why) const {
  if (model == VortexCoreModel::kVatistas && !(vatistas_n >= 1.0 && std::isfinite(vatistas_n))) {
    return OptionCheck("VortexCore", why).Fail("vatistas_n", vatistas_n, "must be finite and >= 1");
  }
  return true;
}

}  // namespace rotorstudy::rotor
