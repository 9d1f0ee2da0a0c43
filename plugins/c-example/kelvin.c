/*
 * kelvin.c -- a minimal tvl plugin in C: the `kelvin` kind, a Kelvin-Voigt
 * element (a spring k in parallel with a viscous dashpot c) between two nodes:
 *
 *     K(omega) = (k + i omega c) [[1, -1], [-1, 1]]
 *
 * Unlike tvl's built-in hysteretic damping k(1 + 2i xi), the loss grows with
 * frequency: the loss factor is omega c / k.
 *
 * Build (from the workspace root):
 *
 *     cc -std=c99 -O2 -Wall -shared -fPIC -I crates/tvl-plugin/include \
 *        -o plugins/c-example/libkelvin.so plugins/c-example/kelvin.c
 *
 * and name it in a .tvl file: `plugin "libkelvin.so"` (or `plugin "kelvin"`,
 * which tvl turns into the platform's libkelvin.so / libkelvin.dylib /
 * kelvin.dll), relative to the .tvl file or along TVL_PLUGIN_PATH.
 */
#include <math.h>
#include <stdio.h>

#include "tvl_plugin.h"

/* The parameters, in the order the host passes their values (SI units). */
static const TvlParam KELVIN_PARAMS[] = {
    {
        sizeof(TvlParam),
        /* required, k > 0, with a typical range (ABI 1.1) */
        TVL_PARAM_REQUIRED | TVL_PARAM_MIN_EXCLUSIVE | TVL_PARAM_TYPICAL,
        "k",
        "spring stiffness",
        0.0,      /* default: ignored for a required parameter */
        0.0,      /* min */
        INFINITY, /* max: none */
        {1, 0, -2, 0}, /* N/m = kg s^-2 */
        1e6, 1e10, /* typical: 1 MN/m to 10 GN/m, outside: tvl::warning::implausible */
        "MN/m",    /* the unit the range is shown in */
        "rail pad and baseplate datasheets (about 50-1000 MN/m)",
    },
    {
        sizeof(TvlParam),
        0, /* optional, c >= 0 */
        "c",
        "dashpot coefficient",
        0.0, /* default */
        0.0,
        INFINITY,
        {1, 0, -1, 0}, /* N s/m = kg s^-1 */
        0.0, 0.0, NULL, NULL, /* no typical range (no TVL_PARAM_TYPICAL) */
    },
};

/* Fill out[8] = K11, K12, K21, K22 as (re, im). May run on several threads at
 * once: it only reads its arguments and writes out and message. */
static int32_t kelvin_stiffness(const void *user_data, const double *values, size_t n_values,
                                double omega, double area, double depth, double out[8],
                                char *message, size_t message_len) {
    (void)user_data;
    (void)area;  /* a total stiffness: the load spreading does not matter */
    (void)depth;
    if (n_values != 2) {
        snprintf(message, message_len, "kelvin: expected 2 parameter values, got %zu", n_values);
        return TVL_STATUS_INTERNAL_ERROR;
    }
    if (!isfinite(omega)) {
        snprintf(message, message_len, "kelvin: angular frequency %g is not finite", omega);
        return TVL_STATUS_OUT_OF_RANGE;
    }
    const double re = values[0];         /* k */
    const double im = omega * values[1]; /* omega c */
    out[0] = re;
    out[1] = im; /* K11 */
    out[2] = -re;
    out[3] = -im; /* K12 */
    out[4] = -re;
    out[5] = -im; /* K21 */
    out[6] = re;
    out[7] = im; /* K22 */
    return TVL_STATUS_OK;
}

static const TvlKind KINDS[] = {
    {
        sizeof(TvlKind),
        0, /* flags: no thickness */
        "kelvin",
        "Kelvin-Voigt spring-dashpot: K = k + i omega c",
        KELVIN_PARAMS,
        sizeof(KELVIN_PARAMS) / sizeof(KELVIN_PARAMS[0]),
        kelvin_stiffness,
        NULL, /* user_data */
    },
};

static const TvlPluginDescriptor DESCRIPTOR = {
    TVL_PLUGIN_ABI_VERSION,
    sizeof(TvlPluginDescriptor),
    "c-example",
    "0.1.0",
    KINDS,
    sizeof(KINDS) / sizeof(KINDS[0]),
};

TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) {
    return &DESCRIPTOR;
}
