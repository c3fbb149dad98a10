/* cdpr/status.h — status codes of the whole library, from one list. */
#ifndef CDPR_STATUS_H
#define CDPR_STATUS_H

#include "cdpr/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* X(name, value, message) */
#define CDPR_STATUS_LIST(X)                                                   \
    X(CDPR_OK, 0, "success")                                                  \
    X(CDPR_ERR_INPUT, -1, "invalid input")                                    \
    X(CDPR_ERR_NOMEM, -2, "out of memory")                                    \
    X(CDPR_ERR_NONFINITE, -3, "non-finite value in the state")                \
    X(CDPR_ERR_SOLVER, -4, "the integrator failed")                           \
    X(CDPR_ERR_STATICS, -5, "the static equilibrium solve did not converge")  \
    X(CDPR_ERR_IO, -6, "input/output error")                                  \
    X(CDPR_ERR_INTERRUPTED, -7, "interrupted")                                \
    X(CDPR_ERR_RANGE, -8, "value out of range")

typedef enum cdpr_status {
#define CDPR_STATUS_ENUM(name, value, msg) name = value,
    CDPR_STATUS_LIST(CDPR_STATUS_ENUM)
#undef CDPR_STATUS_ENUM
} cdpr_status;

/** A static English message for a status code (never NULL). */
CDPR_API const char *cdpr_status_string(cdpr_status s);

#ifdef __cplusplus
}
#endif
#endif
