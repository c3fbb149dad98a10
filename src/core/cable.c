/* cable.c — eq. 3 (activation) and eq. 4 (Voigt rod), kept non-negative, and their inverse. */
#include "cdpr/cable.h"

#include <math.h>

double cdpr_activation(double a, double b, double dl)
{
    double x = a - b * dl;
    if (x > 746.0) return 0.0; /* exp(-x) underflows to 0: the same value, without the underflow path */
    if (x > 0.0) {
        double e = exp(-x);
        return e / (1.0 + e);
    }
    return 1.0 / (1.0 + exp(x));
}

/* The smooth positive part of the Voigt force fv (N): P = eps ln(1 + exp(fv / eps)), eps = k / b, and its
 * derivative dP/dfv = 1 / (1 + exp(-fv / eps)) in (0, 1). Beyond fv / eps = 36.8 the correction
 * eps ln(1 + exp(-fv / eps)) is below half an ulp of fv, so P = fv exactly (cdpr_cable_taut). */
static double positive_part(double fv, double k, double b, double *dP)
{
    if (fv * b > -CDPR_ACTIVATION_SATURATED * k) {
        *dP = 1.0;
        return fv;
    }
    double eps = k / b, z = fv / eps;
    if (!(eps > 0.0)) { /* no elastic stiffness left (E S / l0 underflowed to 0): the limit max(0, fv) */
        *dP = fv > 0.0 ? 1.0 : 0.0;
        return fv > 0.0 ? fv : 0.0;
    }
    if (z > 0.0) {
        double e = exp(-z);
        *dP = 1.0 / (1.0 + e);
        return fv + eps * log1p(e);
    }
    if (z < -746.0) { /* exp(z) underflows to 0: the same values, without the underflow path */
        *dP = 0.0;
        return 0.0;
    }
    double e = exp(z);
    *dP = e / (1.0 + e);
    return eps * log1p(e);
}

/* The one evaluation of the law: f = s P(f_v) (eq. 3 x eq. 4, kept positive) with f_v = k dl + c dl_rate,
 * and df/d(dl) = b s (1 - s) P + s P' k, both terms non-negative. */
double cdpr_cable_force_and_slope(const cdpr_cable_law *law, double l0, double dl, double dl_rate, double *slope)
{
    double k, c;
    cdpr_cable_voigt_coefficients(law, l0, &k, &c);
    double s = cdpr_activation(law->act_a, law->act_b, dl);
    double dP, P = positive_part(k * dl + c * dl_rate, k, law->act_b, &dP);
    *slope = law->act_b * s * (1.0 - s) * P + s * dP * k;
    return s * P;
}

double cdpr_cable_force(const cdpr_cable_law *law, double l0, double dl, double dl_rate)
{
    double slope;
    return cdpr_cable_force_and_slope(law, l0, dl, dl_rate, &slope);
}

double cdpr_cable_force_slope(const cdpr_cable_law *law, double l0, double dl, double dl_rate)
{
    double slope;
    cdpr_cable_force_and_slope(law, l0, dl, dl_rate, &slope);
    return slope;
}

double cdpr_cable_stretch_for_force(const cdpr_cable_law *law, double l0, double f)
{
    double k, c;
    cdpr_cable_voigt_coefficients(law, l0, &k, &c);
    (void)c;
    /* taut: when the linear answer is in the range where the law is exactly linear, it is the answer */
    double dl = f / k;
    if (!(dl < HUGE_VAL)) return dl; /* k = 0 (or f / k overflows): no finite static stretch carries f */
    if (cdpr_cable_taut(law, k, dl, k * dl)) return dl;
    /* f(dl) is strictly increasing from 0 (dl -> -inf) to +inf: bracket the unique root, then Newton
     * safeguarded by bisection */
    double unit = 1.0 / law->act_b, lo = -unit, hi = dl > unit ? dl : unit;
    for (int i = 0; i < 200 && cdpr_cable_force(law, l0, hi, 0.0) < f; ++i) hi = 2.0 * hi;
    for (int i = 0; i < 200 && cdpr_cable_force(law, l0, lo, 0.0) >= f; ++i) lo = 2.0 * lo;
    dl = hi;
    for (int it = 0; it < 200; ++it) {
        double slope, r = cdpr_cable_force_and_slope(law, l0, dl, 0.0, &slope) - f;
        if (r > 0.0) hi = dl; else lo = dl;
        double next = (slope > 0.0) ? dl - r / slope : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (fabs(next - dl) <= 1e-15 * (unit + fabs(dl)) || !(hi - lo > 1e-16 * (unit + fabs(dl)))) {
            dl = next;
            break;
        }
        dl = next;
    }
    return dl;
}

double cdpr_cable_rest_length_for_force(const cdpr_cable_law *law, double L, double f)
{
    /* Solve L - l0 = dl(l0, f) by fixed point on l0; dl depends on l0 only through ES/l0, a
     * contraction with factor ~ dl/L, i.e. 1e-4 for a taut cable. */
    double l0 = L;
    for (int it = 0; it < 50; ++it) {
        double next = L - cdpr_cable_stretch_for_force(law, l0, f);
        if (fabs(next - l0) <= 1e-15 * L) { l0 = next; break; }
        l0 = next;
    }
    return l0;
}

double cdpr_cable_diameter(double area) { return sqrt(4.0 * area / CDPR_PI); }

cdpr_vec3 cdpr_cable_drag(double rho, double cd, double diameter, cdpr_vec3 wind_velocity, cdpr_vec3 cable_vector)
{
    double len = cdpr_v3_norm(cable_vector);
    if (!(len > 0.0)) return cdpr_v3(0.0, 0.0, 0.0);
    cdpr_vec3 e = cdpr_v3_scale(cable_vector, 1.0 / len);
    cdpr_vec3 vn = cdpr_v3_axpy(wind_velocity, -cdpr_v3_dot(wind_velocity, e), e);
    return cdpr_v3_scale(vn, 0.5 * rho * cd * diameter * cdpr_v3_norm(vn) * len);
}
