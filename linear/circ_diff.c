/* Periodic circumferential difference operators (docs/theory.md §15). */
#include "circ_diff.h"

#include <math.h>

void rt_cdiff_stencil(rt_cdiff_kind kind, int flow_sign, double w[5])
{
    if (kind == RT_CDIFF_CENTRAL4) {
        const double c[5] = {1.0 / 12, -8.0 / 12, 0.0, 8.0 / 12, -1.0 / 12};
        for (int k = 0; k < 5; ++k) w[k] = c[k];
        return;
    }
    /* upwind-biased, flow towards +theta: offsets -2, -1, 0, +1 */
    const double c[5] = {1.0 / 6, -6.0 / 6, 3.0 / 6, 2.0 / 6, 0.0};
    if (flow_sign >= 0) {
        for (int k = 0; k < 5; ++k) w[k] = c[k];
    } else {
        /* mirrored: w(k) = -c(-k) */
        for (int k = 0; k < 5; ++k) w[k] = -c[4 - k];
    }
}

void rt_cdiff_symbol(rt_cdiff_kind kind, int flow_sign, double kh, double *re, double *im)
{
    double w[5];
    rt_cdiff_stencil(kind, flow_sign, w);
    double r = 0, s = 0;
    for (int k = -2; k <= 2; ++k) r += w[k + 2] * cos(k * kh), s += w[k + 2] * sin(k * kh);
    *re = r;
    *im = s;
}

void rt_cdiff_apply(rt_cdiff_kind kind, int flow_sign, int n, double h, const double *in, int in_stride, double *out,
                    int out_stride, double scale)
{
    double w[5];
    rt_cdiff_stencil(kind, flow_sign, w);
    const double f = scale / h;
    for (int i = 0; i < n; ++i) {
        double s = 0;
        for (int k = -2; k <= 2; ++k) {
            if (w[k + 2] == 0.0) continue;
            int j = (i + k) % n;
            if (j < 0) j += n;
            s += w[k + 2] * in[(long)j * in_stride];
        }
        out[(long)i * out_stride] += f * s;
    }
}
