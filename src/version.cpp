#include "hilbert_explorer/version.h"

namespace hilbert_explorer {
const char* versionString() { return HE_VERSION_STRING; }
}  // namespace hilbert_explorer
