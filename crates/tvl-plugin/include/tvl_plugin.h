/*
 * tvl_plugin.h -- the tvl component-plugin ABI, version 1.
 *
 * A plugin is a shared library that adds component kinds to tvl. Each kind is a
 * two-node element with a symmetric 2x2 complex dynamic stiffness
 * [[K11, K12], [K21, K22]] at angular frequency omega.
 *
 * The library exports one symbol:
 *
 *     const TvlPluginDescriptor *tvl_plugin_entry(void);
 *
 * returning a pointer to a descriptor that lives as long as the library (a
 * static). The host never unloads a plugin.
 *
 * Rules (the Rust definitions in crates/tvl-plugin/src/abi.rs are the same ABI;
 * a test compares every size and offset):
 *
 *  - Every struct starts with uint32_t struct_size (the descriptor with
 *    uint32_t abi_version before it). Set it to sizeof(the struct). The host
 *    reads abi_version and struct_size before anything else, and accepts a
 *    struct_size at least as large as its own definition.
 *  - The kinds, and the parameters of a kind, are contiguous arrays whose
 *    stride is the struct_size of their first element; all elements of one
 *    array have the same struct_size (a multiple of 8).
 *  - Strings are NUL-terminated UTF-8. Names are identifiers
 *    [A-Za-z_][A-Za-z0-9_]*. A doc may be NULL.
 *  - A kind may not be named like a reserved name, which the host refuses:
 *      built-in kinds:     mass spring mass_spring mat layer rock measured rail
 *      statement keywords: tvl frequency bands plugin track spread load
 *                          compare sweep against transfer limit spectrum
 *                          roughness cost choose profile require
 *    nor like a kind another loaded plugin defines; names are unique within
 *    a plugin.
 *  - Parameter values are in SI units. min <= max; a default lies within
 *    [min, max] (respecting the exclusive flags); use -INFINITY / INFINITY for
 *    no bound.
 *  - A kind with TVL_KIND_HAS_THICKNESS declares a parameter named "thickness"
 *    of dimension length ({0, 1, 0}) with min >= 0; depth and load spreading
 *    advance through it.
 *  - stiffness may be called from several threads at once; it must not keep
 *    pointers to its arguments.
 */
#ifndef TVL_PLUGIN_H
#define TVL_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TVL_PLUGIN_ABI_VERSION 1u

/* Status codes returned by a stiffness function. */
#define TVL_STATUS_OK 0                 /* out holds the stiffness */
#define TVL_STATUS_INVALID_PARAMETERS 1 /* the values are invalid together */
#define TVL_STATUS_OUT_OF_RANGE 2       /* omega, area or depth not supported */
#define TVL_STATUS_INTERNAL_ERROR 3     /* any other failure */
#define TVL_STATUS_PANIC 4              /* a Rust plugin panicked (SDK) */

/* TvlKind.flags */
#define TVL_KIND_HAS_THICKNESS (1u << 0)

/* TvlParam.flags */
#define TVL_PARAM_REQUIRED (1u << 0)      /* must be given; default ignored */
#define TVL_PARAM_MIN_EXCLUSIVE (1u << 1) /* value > min (else >= min) */
#define TVL_PARAM_MAX_EXCLUSIVE (1u << 2) /* value < max (else <= max) */
#define TVL_PARAM_INTEGER (1u << 3)       /* value is an integer (a count) */
#define TVL_PARAM_TYPICAL (1u << 4)       /* ABI 1.1: typical_min..typical_max is set */

/* The size of the message buffer the host passes to a stiffness function. */
#define TVL_MESSAGE_CAPACITY 1024u

/*
 * Fill the dynamic stiffness of one component.
 *
 *   user_data    the kind's user_data, unchanged
 *   values       n_values parameter values in SI, in declaration order
 *                (defaults filled in); n_values == param_count
 *   omega        angular frequency 2*pi*f in rad/s
 *   area, depth  loaded area (m^2) and depth (m) at the component (at its
 *                mid-thickness if it has one); NaN above any `spread`
 *   out          K11, K12, K21, K22 as (re, im) pairs: 8 doubles
 *   message      buffer of message_len bytes for an optional NUL-terminated
 *                UTF-8 message (say why on a non-zero status)
 *
 * Returns a TVL_STATUS_* code. The result must be finite and symmetric
 * (K12 == K21); the host checks.
 */
typedef int32_t (*TvlStiffnessFn)(const void *user_data, const double *values,
                                  size_t n_values, double omega, double area,
                                  double depth, double out[8], char *message,
                                  size_t message_len);

/* An SI dimension as exponents of mass (kg), length (m) and time (s):
 * N/m is {1, 0, -2, 0}, Pa {1, -1, -2, 0}, a ratio or angle {0, 0, 0, 0}. */
typedef struct TvlDimension {
    int8_t mass;
    int8_t length;
    int8_t time;
    int8_t reserved; /* 0 */
} TvlDimension;

typedef struct TvlParam {
    uint32_t struct_size; /* sizeof(TvlParam) */
    uint32_t flags;       /* TVL_PARAM_* */
    const char *name;     /* the key in key=value */
    const char *doc;      /* one line, may be NULL */
    double default_value; /* ignored if TVL_PARAM_REQUIRED */
    double min;           /* -INFINITY for none */
    double max;           /* INFINITY for none */
    TvlDimension dimension;
    /* Appended in ABI 1.1, read only with TVL_PARAM_TYPICAL in flags (so a
     * zero-initialised tail, or a 1.0 struct of TVL_PARAM_V1_0_SIZE bytes,
     * has no typical range). */
    double typical_min;         /* typical range in SI, inclusive */
    double typical_max;         /* (outside it: tvl::warning::implausible) */
    const char *typical_unit;   /* the unit the range is shown in, e.g. "MN/m3"; NULL: SI */
    const char *typical_source; /* where the range comes from; may be NULL */
} TvlParam;

/* sizeof(TvlParam) of ABI 1.0, still accepted. */
#define TVL_PARAM_V1_0_SIZE 56

typedef struct TvlKind {
    uint32_t struct_size; /* sizeof(TvlKind) */
    uint32_t flags;       /* TVL_KIND_* */
    const char *name;     /* the first word of a component statement */
    const char *doc;      /* one line, may be NULL */
    const TvlParam *params;
    size_t param_count;
    TvlStiffnessFn stiffness;
    const void *user_data; /* passed to stiffness; may be NULL */
} TvlKind;

typedef struct TvlPluginDescriptor {
    uint32_t abi_version; /* TVL_PLUGIN_ABI_VERSION */
    uint32_t struct_size; /* sizeof(TvlPluginDescriptor) */
    const char *name;     /* the plugin's name */
    const char *version;  /* the plugin's version, e.g. "0.1.0" */
    const TvlKind *kinds;
    size_t kind_count;
} TvlPluginDescriptor;

typedef const TvlPluginDescriptor *(*TvlPluginEntryFn)(void);

#if defined(_WIN32)
#define TVL_PLUGIN_EXPORT __declspec(dllexport)
#else
#define TVL_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* Define this in the plugin:
 *   TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) {...} */
TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void);

#ifdef __cplusplus
}
#endif

#endif /* TVL_PLUGIN_H */
