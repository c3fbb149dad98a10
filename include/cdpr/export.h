/* cdpr/export.h — symbol visibility: only declarations marked CDPR_API are exported. */
#ifndef CDPR_EXPORT_H
#define CDPR_EXPORT_H
#if defined(CDPR_BUILDING) && defined(__GNUC__)
#define CDPR_API __attribute__((visibility("default")))
#else
#define CDPR_API
#endif
#endif
