/* version.c — the library's version and the commit it was built from (cdpr/version.h). */
#include "cdpr/version.h"

#include "cdpr_commit.h" /* generated at build time by cmake/git_commit.cmake: CDPR_BUILD_COMMIT */

#ifndef CDPR_VERSION_STRING
#error "CDPR_VERSION_STRING must be defined by the build (CMakeLists.txt: project(VERSION))"
#endif

const char *cdpr_version(void) { return CDPR_VERSION_STRING; }

const char *cdpr_build_commit(void) { return CDPR_BUILD_COMMIT; }
