/* cdpr/cdpr.h — all of cdpr's public API in one include (the umbrella header).
 *
 * cdpr simulates, estimates and controls large cable-driven parallel robots: the system of "On Problem
 * of Position and Orientation Errors of Large-Sized Cable-Driven Parallel Robot". Each module has one
 * header, usable on its own; the libraries split by dependency (docs/architecture.md):
 *   cdpr-core (libm only)   math, status, random, cable, model, kinematics, plant, statics, trajectory,
 *                           sensors, estimator, control, filter, wind, damper, fk, distribution,
 *                           workspace, modes, interference, version
 *   cdpr-sim  (SUNDIALS)    sim, block, report
 *   cdpr-io   (libyaml)     scenario, ffi (the interface for foreign-function callers: the Python package)
 * A robot controller that embeds the estimator and the controllers needs only cdpr-core's headers.
 */
#ifndef CDPR_CDPR_H
#define CDPR_CDPR_H

#include "cdpr/export.h"
#include "cdpr/status.h"
#include "cdpr/version.h"
#include "cdpr/math.h"
#include "cdpr/random.h"

#include "cdpr/cable.h"
#include "cdpr/catenary.h"
#include "cdpr/model.h"
#include "cdpr/model_error.h"
#include "cdpr/kinematics.h"
#include "cdpr/plant.h"
#include "cdpr/statics.h"
#include "cdpr/trajectory.h"

#include "cdpr/sensors.h"
#include "cdpr/estimator.h"
#include "cdpr/control.h"
#include "cdpr/filter.h"
#include "cdpr/wind.h"
#include "cdpr/damper.h"

#include "cdpr/fk.h"
#include "cdpr/distribution.h"
#include "cdpr/workspace.h"
#include "cdpr/modes.h"
#include "cdpr/interference.h"

#include "cdpr/block.h"
#include "cdpr/sim.h"
#include "cdpr/report.h"

#include "cdpr/scenario.h"
#include "cdpr/ffi.h"

#endif
