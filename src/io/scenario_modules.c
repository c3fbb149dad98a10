/* scenario_modules.c — the simulation modules a scenario asks for. */
#include <string.h>

#include "cdpr/scenario.h"

cdpr_sim_modules cdpr_scenario_modules(const cdpr_scenario *sc)
{
    cdpr_sim_modules m;
    memset(&m, 0, sizeof m);
    m.wind = &sc->wind;
    m.sensors = &sc->sensors.def;
    m.sensors_ideal = sc->sensors.ideal;
    m.estimator = &sc->control.estimator;
    m.controller = &sc->control.controller;
    m.control_enabled = sc->control.enabled;
    m.no_observer = !sc->control.observe;
    m.winch = &sc->control.winch;
    m.filter_vertical = &sc->filter.vertical;
    m.filter_attitude = &sc->filter.attitude;
    return m;
}
