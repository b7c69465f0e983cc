#pragma once
// Version and git revision of the build. FSVF_GIT_REVISION expands to a function call so that the
// revision lives in one generated file: a new commit recompiles one file, not the whole tree
// (ccache stays warm). The revision is read when CMake configures (scripts/test always does).
// FSVF_SOURCE_DIR likewise (a clone in another folder keeps ccache hits: scripts/test sets
// CCACHE_BASEDIR so that no absolute path reaches a compile command's hash).
namespace fsvf {
const char* GitRevision();
const char* SourceDir();
}  // namespace fsvf
#ifndef FSVF_GIT_REVISION
#define FSVF_GIT_REVISION (::fsvf::GitRevision())
#endif
#ifndef FSVF_SOURCE_DIR
#define FSVF_SOURCE_DIR (::fsvf::SourceDir())
#endif
