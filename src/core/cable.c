/* cable.c — eq. 3 (activation) and eq. 4 (Voigt rod) and their inverse. */
#include "cdpr/cable.h"

#include <math.h>

double cdpr_activation(double a, double b, double dl)
{
    double x = a - b * dl;
    if (x > 0.0) {
        double e = exp(-x);
        return e / (1.0 + e);
    }
    return 1.0 / (1.0 + exp(x));
}

/* The one evaluation of the law: f = f_v s (eq. 3 x eq. 4) and df/d(dl) = k s + f_v b s (1 - s). */
double cdpr_cable_force_and_slope(const cdpr_cable_law *law, double l0, double dl, double dl_rate, double *slope)
{
    double s = cdpr_activation(law->act_a, law->act_b, dl);
    double fv = (law->ES * dl + law->etaS * dl_rate) / l0;
    *slope = law->ES / l0 * s + fv * law->act_b * s * (1.0 - s);
    return fv * s;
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
    /* Start from the linear law (activation 1), which is above the answer's activation-free
     * stretch; f(dl) is increasing for dl > 0, so Newton converges from the right. */
    double dl = f * l0 / law->ES;
    if (dl < 0.0) dl = 0.0;
    /* taut: when 1 - activation is below double precision at the linear answer, it is the answer */
    if (cdpr_cable_fully_active(law, dl)) return dl;
    double lo = 0.0, hi = dl;
    /* bracket: grow hi until force(hi) >= f */
    for (int i = 0; i < 200 && cdpr_cable_force(law, l0, hi, 0.0) < f; ++i) hi = 2.0 * hi + 1e-9;
    dl = hi;
    for (int it = 0; it < 100; ++it) {
        double r = cdpr_cable_force(law, l0, dl, 0.0) - f;
        if (r > 0.0) hi = dl; else lo = dl;
        double k = cdpr_cable_force_slope(law, l0, dl, 0.0);
        double next = (k > 0.0) ? dl - r / k : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (fabs(next - dl) <= 1e-15 * (1.0 + fabs(dl)) || hi - lo <= 1e-16) { dl = next; break; }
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
