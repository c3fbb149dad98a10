/* cdpr/random.h — a seeded, portable random generator owned by its user (never a global).
 * xoshiro256** seeded through splitmix64; normal deviates by the Marsaglia polar method.
 * The same seed gives the same sequence on every platform. */
#ifndef CDPR_RANDOM_H
#define CDPR_RANDOM_H

#include <stdint.h>

#include "cdpr/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Generator state; copy it to fork a stream. */
typedef struct cdpr_rng {
    uint64_t s[4];     /**< xoshiro256** state */
    double spare;      /**< the second normal deviate of the last polar pair */
    int has_spare;     /**< 1 when spare is valid */
} cdpr_rng;

/** Seeds the generator; stream selects an independent sub-stream for the same seed. */
CDPR_API void cdpr_rng_seed(cdpr_rng *rng, uint64_t seed, uint64_t stream);
/** A uniform 64-bit integer. */
CDPR_API uint64_t cdpr_rng_next(cdpr_rng *rng);
/** A uniform double in [0, 1). */
CDPR_API double cdpr_rng_uniform(cdpr_rng *rng);
/** A standard normal deviate (mean 0, variance 1). */
CDPR_API double cdpr_rng_normal(cdpr_rng *rng);

#ifdef __cplusplus
}
#endif
#endif
