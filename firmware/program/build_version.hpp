#pragma once
/// What this build is: the project version (CMakeLists.txt) and the git revision of the source
/// tree it was built from ("unknown" outside a git checkout; "-dirty" when it had local
/// changes). Generated at build time by cmake/ExcavatorVersion.cmake.
#include <string_view>

namespace excavator::program {

extern const std::string_view kProjectVersion;
extern const std::string_view kGitRevision;

}  // namespace excavator::program
