/* cdpr/version.h — what a build of cdpr is: its version, the commit it was built from, and the
 * versions of the libraries it links (asked of those libraries at run time). */
#ifndef CDPR_VERSION_H
#define CDPR_VERSION_H

#include <stddef.h>

#include "cdpr/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The library's version, "MAJOR.MINOR.PATCH" (static string, never NULL). */
CDPR_API const char *cdpr_version(void);

/** The git commit the library was built from: 12 hex digits, "-dirty" appended when the work tree
 * had uncommitted changes, or "unknown" outside a git checkout (static string, never NULL). */
CDPR_API const char *cdpr_build_commit(void);

/** The SUNDIALS version the simulation library runs with, as SUNDIALS reports it at run time
 * (SUNDIALSGetVersion), and the version of the headers it was compiled against: writes
 * "6.4.1 (headers 6.4.1)" into buf (size n, cut if needed). Defined by the simulation library
 * (src/sim/integrator.c, the one file that includes SUNDIALS). Returns the snprintf result. */
CDPR_API int cdpr_sundials_version(char *buf, size_t n);

/** The libyaml version the input library runs with, as libyaml reports it at run time
 * (yaml_get_version_string, e.g. "0.2.5"; <yaml.h> has no compile-time version), written into buf
 * like cdpr_sundials_version. Defined by the input library (src/io/yaml_tree.c, the one file that
 * includes libyaml). */
CDPR_API int cdpr_yaml_version(char *buf, size_t n);

#ifdef __cplusplus
}
#endif

#endif
