/* damper.c — eq. 18 in the frequency domain and Den Hartog's tuning of the torsional damper. */
#include "cdpr/damper.h"

#include <math.h>

static cdpr_complex cx(double re, double im)
{
    cdpr_complex z = {re, im};
    return z;
}
static cdpr_complex cx_mul(cdpr_complex a, cdpr_complex b) { return cx(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re); }
static cdpr_complex cx_sub(cdpr_complex a, cdpr_complex b) { return cx(a.re - b.re, a.im - b.im); }
static cdpr_complex cx_div(cdpr_complex a, cdpr_complex b)
{
    /* Smith's algorithm: no overflow for large |b| */
    if (fabs(b.re) >= fabs(b.im)) {
        double r = b.im / b.re, d = b.re + b.im * r;
        return cx((a.re + a.im * r) / d, (a.im - a.re * r) / d);
    }
    double r = b.re / b.im, d = b.re * r + b.im;
    return cx((a.re * r + a.im) / d, (a.im * r - a.re) / d);
}

cdpr_status cdpr_damper_steady_response(const cdpr_torsion_system *s, double M0, double omega, cdpr_complex *phi,
                                        cdpr_complex *phi_d)
{
    /* phi = P e^{i w t}, phi_d = Q e^{i w t} in eq. 18:
     *   [ c + c_d - w^2 J + i w (b + b_d)     -(c_d + i w b_d)      ] [P]   [M0]
     *   [ -(c_d + i w b_d)                    c_d - w^2 J_d + i w b_d ] [Q] = [ 0] */
    double w = omega;
    cdpr_complex a11 = cx(s->c + s->c_d - w * w * s->J, w * (s->b + s->b_d));
    cdpr_complex a12 = cx(-s->c_d, -w * s->b_d);
    cdpr_complex a22 = cx(s->c_d - w * w * s->J_d, w * s->b_d);
    cdpr_complex det = cx_sub(cx_mul(a11, a22), cx_mul(a12, a12));
    if (!(det.re != 0.0 || det.im != 0.0) || !isfinite(det.re) || !isfinite(det.im)) return CDPR_ERR_RANGE;
    cdpr_complex m = cx(M0, 0.0);
    /* Cramer: P = M0 a22 / det, Q = -a12 M0 / det */
    if (phi) *phi = cx_div(cx_mul(m, a22), det);
    if (phi_d) *phi_d = cx_div(cx_mul(cx(-a12.re, -a12.im), m), det);
    return CDPR_OK;
}

cdpr_den_hartog cdpr_den_hartog_tuning(double J, double J_d, double omega_p)
{
    cdpr_den_hartog t;
    double mu = J_d / J;
    t.mass_ratio = mu;
    t.freq_ratio = 1.0 / (1.0 + mu);
    t.damping_ratio = sqrt(3.0 * mu / (8.0 * (1.0 + mu) * (1.0 + mu) * (1.0 + mu)));
    t.omega_d = t.freq_ratio * omega_p;
    t.c_d = J_d * t.omega_d * t.omega_d;
    t.b_d = 2.0 * t.damping_ratio * J_d * omega_p;
    t.peak = sqrt(1.0 + 2.0 / mu);
    return t;
}

double cdpr_den_hartog_platform_frequency(double J, double J_d, double c_d)
{
    return sqrt(c_d / J_d) * (1.0 + J_d / J);
}

double cdpr_damper_damping_ratio(double J_d, double b_d, double omega_p) { return b_d / (2.0 * J_d * omega_p); }

double cdpr_yaw_natural_frequency(double k, double J) { return k > 0.0 ? sqrt(k / J) : 0.0; }

double cdpr_damper_moment(double c_d, double b_d, double phi, double phi_rate, double phi_d, double phi_d_rate)
{
    return c_d * (phi_d - phi) + b_d * (phi_d_rate - phi_rate);
}
