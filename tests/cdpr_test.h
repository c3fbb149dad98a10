/* cdpr_test.h — what every cmocka test of cdpr includes. */
#ifndef CDPR_TEST_H
#define CDPR_TEST_H
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

/* cmocka 1.1's assert_float_equal compares floats; this compares doubles with an absolute tolerance. */
#define assert_near(a, b, tol)                                                                       \
    do {                                                                                             \
        double a_ = (a), b_ = (b), t_ = (tol);                                                       \
        if (!(fabs(a_ - b_) <= t_)) {                                                                \
            print_error("%s = %.17g, expected %s = %.17g within %.3g (diff %.3g)\n", #a, a_, #b, b_, \
                        t_, a_ - b_);                                                                \
            fail();                                                                                  \
        }                                                                                            \
    } while (0)
/* relative tolerance */
#define assert_rel(a, b, rtol) assert_near((a), (b), (rtol) * fabs((double)(b)))
#endif
