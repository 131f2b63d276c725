#pragma once

namespace clastic {
/// "MAJOR.MINOR.PATCH (git <hash>)", set at configure time.
const char* version_string();
} // namespace clastic
