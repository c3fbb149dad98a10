/* plant_sag.h — the plant's tensions for sagging cables (private): Irvine's catenary (cdpr/catenary.h) in
 * place of the straight cable, with the towers' bending solved together (eq. 7 superposed). */
#ifndef CDPR_PLANT_SAG_H
#define CDPR_PLANT_SAG_H

#include "cdpr/plant.h"

/* Cable i (on no tower, sag irvine): its tension, stretch and end tangent into w. */
void cdpr_plant_sag_cable(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int i);

/* Every cable of tower t, at least one of which sags (the others hang with weight 0): tensions, stretches,
 * end tangents, elongations, anchor displacements and the tower's tip into w. */
void cdpr_plant_sag_tower(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int t);

#endif
