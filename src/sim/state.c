/* state.c — the run state of a simulation as bytes: what cdpr_sim_save writes, in this order:
 *   header      magic, total size, cables, blocks (a restore checks them against the simulation);
 *   run         time, plant state, sample and row counters, counters (struct sim_run);
 *   signals     what the stages hand each other (cdpr_signals without its pointer);
 *   arrays      the cables' corrections and the held open-loop rest lengths;
 *   plant       the evaluation counters of the two plant work areas, and their sagging cables' warm starts
 *               (a catenary solve starts from the last solution, so continuing needs it);
 *   integrator  its evolving state (cdpr_integrator_save);
 *   blocks      each block's state region, in the blocks' order.
 * Everything else of a simulation is set-up (read-only) or scratch (recomputed before use).
 */
#include "sim/sim_internal.h"

#include <string.h>

#define STATE_MAGIC 0x314d495352504443ull /* "CDPRSIM1" */

typedef struct state_header {
    unsigned long long magic;
    unsigned long long size;
    int n_cables, n_blocks;
} state_header;

typedef struct plant_counters {
    long work_evaluations, work_iterations, data_evaluations, data_iterations;
    int work_failures, data_failures;
} plant_counters;

static size_t block_state_size(const cdpr_block *b)
{
    return b->ops->state_size && b->ops->state ? b->ops->state_size(b->self) : 0;
}

size_t cdpr_sim_compute_state_size(const cdpr_sim *s)
{
    size_t n = (size_t)s->model->n_cables;
    size_t bytes = sizeof(state_header) + sizeof(sim_run) + sizeof(cdpr_signals) + 2 * n * sizeof(double) +
                   sizeof(plant_counters) + 2 * n * sizeof(cdpr_catenary_memory) + cdpr_integrator_state_size(s->integ);
    for (int b = 0; b < s->n_blocks; ++b) bytes += block_state_size(&s->blocks[b]);
    return bytes;
}

size_t cdpr_sim_state_size(const cdpr_sim *s) { return s->state_bytes; }

cdpr_status cdpr_sim_save(const cdpr_sim *s, void *buf, size_t size)
{
    if (!buf || size < s->state_bytes) return CDPR_ERR_RANGE;
    unsigned char *p = buf;
    size_t n = (size_t)s->model->n_cables;
    state_header h = {STATE_MAGIC, s->state_bytes, s->model->n_cables, s->n_blocks};
    plant_counters pc = {s->work->evaluations, s->work->tower_iterations_total, s->data->evaluations,
                         s->data->tower_iterations_total, s->work->tower_failures, s->data->tower_failures};
    memcpy(p, &h, sizeof h);
    p += sizeof h;
    memcpy(p, &s->run, sizeof s->run);
    p += sizeof s->run;
    memcpy(p, &s->sig, sizeof s->sig);
    p += sizeof s->sig;
    memcpy(p, s->sig.correction, n * sizeof(double));
    p += n * sizeof(double);
    memcpy(p, s->held_l0, n * sizeof(double));
    p += n * sizeof(double);
    memcpy(p, &pc, sizeof pc);
    p += sizeof pc;
    memcpy(p, s->work->sag_memory, n * sizeof(cdpr_catenary_memory));
    p += n * sizeof(cdpr_catenary_memory);
    memcpy(p, s->data->sag_memory, n * sizeof(cdpr_catenary_memory));
    p += n * sizeof(cdpr_catenary_memory);
    cdpr_integrator_save(s->integ, p);
    p += cdpr_integrator_state_size(s->integ);
    for (int b = 0; b < s->n_blocks; ++b) {
        const cdpr_block *bl = &s->blocks[b];
        size_t k = block_state_size(bl);
        if (k) memcpy(p, bl->ops->state(bl->self), k);
        p += k;
    }
    return CDPR_OK;
}

cdpr_status cdpr_sim_restore(cdpr_sim *s, const void *buf, size_t size)
{
    const unsigned char *p = buf;
    state_header h;
    if (!buf || size < sizeof h) return CDPR_ERR_INPUT;
    memcpy(&h, p, sizeof h);
    if (h.magic != STATE_MAGIC || h.size != s->state_bytes || size < s->state_bytes || h.n_cables != s->model->n_cables ||
        h.n_blocks != s->n_blocks)
        return CDPR_ERR_INPUT;
    p += sizeof h;
    size_t n = (size_t)s->model->n_cables;
    memcpy(&s->run, p, sizeof s->run);
    p += sizeof s->run;
    double *corr = s->sig.correction;
    memcpy(&s->sig, p, sizeof s->sig);
    s->sig.correction = corr;
    p += sizeof s->sig;
    memcpy(corr, p, n * sizeof(double));
    memcpy(s->correction_in_force, corr, n * sizeof(double)); /* the restored integrator started with them */
    p += n * sizeof(double);
    memcpy(s->held_l0, p, n * sizeof(double));
    p += n * sizeof(double);
    plant_counters pc;
    memcpy(&pc, p, sizeof pc);
    p += sizeof pc;
    const unsigned char *sag_work = p, *sag_data = p + n * sizeof(cdpr_catenary_memory);
    p += 2 * n * sizeof(cdpr_catenary_memory);
    memcpy(s->work->sag_memory, sag_work, n * sizeof(cdpr_catenary_memory));
    if (cdpr_integrator_restore(s->integ, p, s->run.t, s->run.y) != 0) return CDPR_ERR_SOLVER;
    memcpy(s->work->sag_memory, sag_work, n * sizeof(cdpr_catenary_memory));
    p += cdpr_integrator_state_size(s->integ);
    for (int b = 0; b < s->n_blocks; ++b) {
        const cdpr_block *bl = &s->blocks[b];
        size_t k = block_state_size(bl);
        if (k) memcpy(bl->ops->state(bl->self), p, k);
        p += k;
    }
    s->err[0] = '\0';
    cdpr_sim_forget_stage(s);
    memcpy(s->data->sag_memory, sag_data, n * sizeof(cdpr_catenary_memory));
    cdpr_sim_evaluate_data(s); /* the plant at the restored state; then the counters and warm starts as saved */
    memcpy(s->data->sag_memory, sag_data, n * sizeof(cdpr_catenary_memory));
    s->work->evaluations = pc.work_evaluations;
    s->work->tower_iterations_total = pc.work_iterations;
    s->data->evaluations = pc.data_evaluations;
    s->data->tower_iterations_total = pc.data_iterations;
    s->work->tower_failures = pc.work_failures;
    s->data->tower_failures = pc.data_failures;
    return CDPR_OK;
}

cdpr_status cdpr_sim_reset(cdpr_sim *s) { return cdpr_sim_restore(s, s->initial, s->state_bytes); }
