#pragma once
// Version and git revision of the build. FSVF_GIT_REVISION expands to a function call so that the
// revision lives in one generated file: a new commit recompiles one file, not the whole tree
// (ccache stays warm). The revision is read when CMake configures (scripts/test always does).
namespace fsvf {
const char* GitRevision();
}  // namespace fsvf
#ifndef FSVF_GIT_REVISION
#define FSVF_GIT_REVISION (::fsvf::GitRevision())
#endif
