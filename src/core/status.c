/* status.c — messages of the status list in cdpr/status.h. */
#include "cdpr/status.h"

const char *cdpr_status_string(cdpr_status s)
{
    switch (s) {
#define CDPR_STATUS_CASE(name, value, msg) \
    case name: return msg;
        CDPR_STATUS_LIST(CDPR_STATUS_CASE)
#undef CDPR_STATUS_CASE
    }
    return "unknown status";
}
