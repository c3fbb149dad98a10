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

/* What a tower's catenaries solve in place of the cables' own rest lengths, by the tower's cable slot (K entries):
 * over a pulley the free segment's rest length and its share of the run's stretch rate (plant_pulley_sag.c). */
typedef struct cdpr_sag_overlay {
    double rest_length[CDPR_MAX_CABLES_PER_TOWER]; /* m */
    double rate_share[CDPR_MAX_CABLES_PER_TOWER];  /* 1 */
} cdpr_sag_overlay;

/* cdpr_plant_sag_tower for a bending tower with the overlay's rest lengths and rate shares (NULL = the cables'). */
void cdpr_plant_sag_tower_with(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int t,
                               const cdpr_sag_overlay *ov);

/* A sagging pulley cable i (on no tower or a rigid one): its free segment's catenary to the exit point where it
 * leaves the rim tangentially, the winch segment and the wrap (plant_pulley_sag.c). */
void cdpr_plant_pulley_sag_cable(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int i);

/* Tower t, at least one of whose cables sags and one runs over a pulley: every cable, with its bending. */
void cdpr_plant_pulley_sag_tower(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int t);

#endif
