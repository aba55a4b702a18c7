/* Numerical building blocks: Gauss-Legendre quadrature, a bracketing root finder, and the
 * Runge-Kutta-Gill integrator of docs/model.md section 8. Plain C, no allocation, no globals. */
#ifndef NUMERICS_H
#define NUMERICS_H

#include <math.h>

/* Gauss-Legendre rule with n nodes on [-1, 1] (n = 1..GL_MAX_NODES), nodes and weights from
 * tables computed once at compile time (static const data; no runtime initialisation). */
#define GL_MAX_NODES 64

/* A hot loop's helper that clang must inline whatever its heuristics say: clang (zig cc, which
 * builds the linux64 FMU binaries) otherwise keeps the tangential pass's node as a call, 6 % of
 * a doStep; gcc inlines these already (the few it would not are forced for gcc as well where
 * they are defined; docs/performance.md). Inlining changes no result. */
#if defined(__clang__)
#define T4WS_ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define T4WS_ALWAYS_INLINE static inline
#endif
typedef struct GaussRule {
    int n;
    const double *x;   /* nodes on [-1, 1] */
    const double *w;   /* weights */
} GaussRule;

/* The packed tables (generated into gauss_tables.c by scripts/gen_gauss_tables.py; the rule
 * with n nodes occupies entries gl_table_offset[n-1] .. gl_table_offset[n]-1). */
extern const int gl_table_offset[GL_MAX_NODES + 1];
extern const double gl_table_x[];
extern const double gl_table_w[];

/* Returns the rule with n nodes, or the nearest supported n if that n is not tabulated (inline:
 * each force pass asks for its rule). */
static inline GaussRule gauss_legendre(int n)
{
    GaussRule g;
    int k;
    if (n < 1) n = 1;
    if (n > GL_MAX_NODES) n = GL_MAX_NODES;
    k = gl_table_offset[n - 1];
    g.n = n;
    g.x = &gl_table_x[k];
    g.w = &gl_table_w[k];
    return g;
}

/* Bracketing root finder (Brent's method) for f(x) = 0 on [a, b] with f(a) f(b) <= 0.
 * Returns 0 on success (root in *x), 1 if the bracket does not straddle a sign change
 * (then *x is the end with the smaller |f|), 2 if maxit was reached (best estimate in *x).
 * Tolerance: |x - root| <= xtol (absolute). Works on discontinuous monotone f as well:
 * it converges to the jump. */
typedef double (*RootFn)(double x, void *ctx);

/* The problem: f with its context ctx, and the bracket [a, b] with fa = f(a), fb = f(b). */
typedef struct RootBracket {
    RootFn f;
    void *ctx;
    double a, b, fa, fb;
} RootBracket;

int root_brent(const RootBracket *br, double xtol, int maxit, double *x);

/* The same, also stopping as soon as a point with |f| <= ftol has been evaluated (ftol <= 0:
 * only the bracket tolerance, i.e. root_brent). */
int root_brent_ftol(const RootBracket *br, double xtol, double ftol, int maxit, double *x);

/* Kernels for the wheel-soil quadrature loop, inlined so that the loop makes no calls. Not
 * replacements for libm in general: each covers the range the loop needs, to within a few ulp
 * of libm (fmu_test/c/test_kernels.c checks them). Plain C99 arithmetic, no -ffast-math. */

/* 2^(j/64), j = 0..63, correctly rounded (numerics.c). */
extern const double exp2_frac_table[64];

/* exp(x) for x <= 0 (0 below -708, NaN passes through): x = (k/64) ln2 + r with |r| <= ln2/128,
 * e^x = 2^floor(k/64) 2^((k mod 64)/64) e^r, e^r - 1 by its Taylor series to r^6 (truncation
 * < 3e-20) in a shallow (Estrin-like) form; 2^floor(k/64) built in the exponent bits. */
static inline double exp_nonpositive(double x)
{
    const double inv_ln2_64 = 92.332482616893658;              /* 64 / ln 2 */
    const double ln2_64_hi = 6.93147180369123816490e-01 / 64.0; /* 32 significant bits */
    const double ln2_64_lo = 1.90821492927058770002e-10 / 64.0;
    const double shifter = 6755399441055744.0;                 /* 1.5 * 2^52: rounds */
    double kd, r, r2, p, t;
    unsigned long long K;
    union { double d; unsigned long long u; } scale;
    if (!(x > -708.0)) return x != x ? x : 0.0;
    kd = (x * inv_ln2_64 + shifter) - shifter;     /* k = round(64 x / ln 2), -65400 <= k <= 0 */
    r = (x - kd * ln2_64_hi) - kd * ln2_64_lo;
    r2 = r * r;
    p = r + r2 * ((0.5 + r * (1.0 / 6.0))
                  + r2 * ((1.0 / 24.0 + r * (1.0 / 120.0)) + r2 * (1.0 / 720.0)));
    K = (unsigned long long)((long long)kd + 64 * 1100);   /* k shifted positive */
    scale.u = ((K >> 6) - 1100 + 1023) << 52;             /* 2^floor(k/64), a normal number */
    t = exp2_frac_table[K & 63];
    return (t + t * p) * scale.d;
}

/* Two lanes of doubles, for the mirror node pairs of the quadrature loops: gcc's and clang's
 * vector extension (SSE2 on x86-64, NEON on arm64), where each lane's operation is the scalar
 * IEEE operation, so a lane gives the bits the scalar code gives. Other compilers (and
 * -DT4WS_SCALAR_PAIRS) take the scalar path, written to give the same bits. */
#if (defined(__GNUC__) || defined(__clang__)) && !defined(T4WS_SCALAR_PAIRS)
#define T4WS_PAIRS 1
typedef double T4Pair __attribute__((vector_size(16)));
typedef unsigned long long T4PairBits __attribute__((vector_size(16)));
/* exp_nonpositive on both lanes, bit for bit its scalar result per lane: the same reduction
 * and polynomial; k from the bits of x 64/ln2 + 1.5 2^52 (an integer-valued double in
 * [2^52, 2^53), so its bits less the shifter's are k exactly, as the scalar conversion gives) */
static inline T4Pair exp_nonpositive_pair(T4Pair x)
{
    const double inv_ln2_64 = 92.332482616893658;
    const double ln2_64_hi = 6.93147180369123816490e-01 / 64.0;
    const double ln2_64_lo = 1.90821492927058770002e-10 / 64.0;
    const double shifter = 6755399441055744.0;
    T4Pair t, kd, r, r2, p, tab;
    T4PairBits K, sh = (T4PairBits){0x4338000000000000ULL, 0x4338000000000000ULL}, scale;
    if (!(x[0] > -708.0 && x[1] > -708.0))   /* underflow or NaN in a lane: the scalar path */
        return (T4Pair){exp_nonpositive(x[0]), exp_nonpositive(x[1])};
    t = x * inv_ln2_64 + shifter;
    kd = t - shifter;
    r = (x - kd * ln2_64_hi) - kd * ln2_64_lo;
    r2 = r * r;
    p = r + r2 * ((0.5 + r * (1.0 / 6.0))
                  + r2 * ((1.0 / 24.0 + r * (1.0 / 120.0)) + r2 * (1.0 / 720.0)));
    K = (T4PairBits)t - sh + 64 * 1100;
    scale = ((K >> 6) - 1100 + 1023) << 52;
    tab = (T4Pair){exp2_frac_table[K[0] & 63], exp2_frac_table[K[1] & 63]};
    return (tab + tab * p) * (T4Pair)scale;
}
#endif
/* The two sin/cos series below as one body for a scalar double and for the two lanes of a
 * T4Pair (the same expressions, so each lane gives the scalar kernel's bits). */
#define T4_SINCOS_SHORT_BODY(T)                                                                \
    T y2 = y * y, y4 = y2 * y2, y8 = y4 * y4, ps, pc;                                         \
    ps = ((-1.0 / 6.0 + y2 * (1.0 / 120.0)) + y4 * (-1.0 / 5040.0 + y2 * (1.0 / 362880.0)))   \
       + y8 * ((-1.0 / 39916800.0 + y2 * (1.0 / 6227020800.0))                               \
               + y4 * (-1.0 / 1307674368000.0 + y2 * (1.0 / 355687428096000.0)));            \
    *s = y + y * y2 * ps;                                                                     \
    pc = ((0.5 - y2 * (1.0 / 24.0)) + y4 * (1.0 / 720.0 - y2 * (1.0 / 40320.0)))              \
       + y8 * ((1.0 / 3628800.0 - y2 * (1.0 / 479001600.0))                                   \
               + y4 * ((1.0 / 87178291200.0 - y2 * (1.0 / 20922789888000.0))                  \
                       + y4 * (1.0 / 6402373705728000.0)));                                   \
    *c = 1.0 - y2 * pc
#define T4_SINCOS_SMALL_BODY(T)                                                                \
    T y2 = y * y, y4 = y2 * y2, y8 = y4 * y4, ps, pc;                                         \
    ps = ((-1.0 / 6.0 + y2 * (1.0 / 120.0)) + y4 * (-1.0 / 5040.0 + y2 * (1.0 / 362880.0)))   \
       + y8 * (-1.0 / 39916800.0);                                                            \
    *s = y + y * y2 * ps;                                                                     \
    pc = ((0.5 - y2 * (1.0 / 24.0)) + y4 * (1.0 / 720.0 - y2 * (1.0 / 40320.0)))              \
       + y8 * (1.0 / 3628800.0 - y2 * (1.0 / 479001600.0));                                   \
    *c = 1.0 - y2 * pc
/* sin(y) and cos(y) for |y| <= 0.8 (half a contact segment), Taylor series to y^17 and y^18
 * (truncation < 1e-19), evaluated in pairs of coefficients to keep the dependency chains short. */
static inline void sincos_short(double y, double *s, double *c)
{
    T4_SINCOS_SHORT_BODY(double);
}

/* sin(y) and cos(y) for |y| <= 0.25 (the nodes of a contact of entry angle up to 0.5 rad):
 * the series of sincos_short to y^11 and y^12 (truncation below 3e-18 |y| for sin, 5e-20 for
 * cos), six fewer coefficients; same shallow form. */
static inline void sincos_small(double y, double *s, double *c)
{
    T4_SINCOS_SMALL_BODY(double);
}
#ifdef T4WS_PAIRS
/* sincos_short and sincos_small on both lanes: their bodies, so each lane gives the bits of
 * the scalar kernel */
static inline void sincos_short_pair(T4Pair y, T4Pair *s, T4Pair *c)
{
    T4_SINCOS_SHORT_BODY(T4Pair);
}
static inline void sincos_small_pair(T4Pair y, T4Pair *s, T4Pair *c)
{
    T4_SINCOS_SMALL_BODY(T4Pair);
}
#endif
/* ln(x) for a positive normal finite x (the caller guards): x = 2^e m with m in [1/sqrt 2,
 * sqrt 2), ln m = 2 atanh(s) = 2 (s + s^3/3 + ... + s^23/23), s = (m - 1)/(m + 1), |s| <= 0.172
 * (truncation < 1e-19), ln 2 in two parts. */
static inline double log_positive(double x)
{
    const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
    union { double d; unsigned long long u; } v;
    double m, s, s2, s4, s8, p, e;
    int ex;
    v.d = x;
    ex = (int)((v.u >> 52) & 0x7ff) - 1023;
    v.u = (v.u & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;   /* m in [1, 2) */
    m = v.d;
    if (m > 1.4142135623730951) { m *= 0.5; ++ex; }
    s = (m - 1.0) / (m + 1.0);
    s2 = s * s; s4 = s2 * s2; s8 = s4 * s4;
    p = ((1.0 / 3.0 + s2 * (1.0 / 5.0)) + s4 * (1.0 / 7.0 + s2 * (1.0 / 9.0)))
      + s8 * (((1.0 / 11.0 + s2 * (1.0 / 13.0)) + s4 * (1.0 / 15.0 + s2 * (1.0 / 17.0)))
              + s8 * ((1.0 / 19.0 + s2 * (1.0 / 21.0)) + s4 * (1.0 / 23.0)));
    e = (double)ex;
    return e * ln2_hi + ((2.0 * s + 2.0 * s * s2 * p) + e * ln2_lo);
}

#ifdef T4WS_PAIRS
/* log_positive on both lanes (each a positive normal finite number): its operations, so each
 * lane gives the scalar kernel's bits */
static inline T4Pair log_positive_pair(T4Pair x)
{
    typedef long long T4PairInt __attribute__((vector_size(16)));
    const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
    const T4PairBits mant = {0x000fffffffffffffULL, 0x000fffffffffffffULL};
    const T4PairBits one = {0x3ff0000000000000ULL, 0x3ff0000000000000ULL};
    T4PairBits v = (T4PairBits)x;
    T4PairInt ex = (T4PairInt)((v >> 52) & 0x7ff) - 1023, big;
    T4Pair m, s, s2, s4, s8, p, e;
    m = (T4Pair)((v & mant) | one);   /* in [1, 2) */
    big = (T4PairInt)(m > 1.4142135623730951);   /* -1 where m is halved */
    m = (T4Pair)(((T4PairBits)(m * 0.5) & (T4PairBits)big)
                 | ((T4PairBits)m & ~(T4PairBits)big));
    ex -= big;
    s = (m - 1.0) / (m + 1.0);
    s2 = s * s; s4 = s2 * s2; s8 = s4 * s4;
    p = ((1.0 / 3.0 + s2 * (1.0 / 5.0)) + s4 * (1.0 / 7.0 + s2 * (1.0 / 9.0)))
      + s8 * (((1.0 / 11.0 + s2 * (1.0 / 13.0)) + s4 * (1.0 / 15.0 + s2 * (1.0 / 17.0)))
              + s8 * ((1.0 / 19.0 + s2 * (1.0 / 21.0)) + s4 * (1.0 / 23.0)));
    e = (T4Pair){(double)ex[0], (double)ex[1]};
    return e * ln2_hi + ((2.0 * s + 2.0 * s * s2 * p) + e * ln2_lo);
}
#endif
/* x^n for 0 < x <= 1 (x >= 1e-300) and 0 < n <= 50: exp(n ln x) by the two kernels above
 * (n ln x <= 0), within about 1e-15 relative of pow (the error of n ln x, absolute). */
static inline double pow_unit(double x, double n)
{
    return exp_nonpositive(n * log_positive(x));
}

/* sin x and cos x from libm: one sincos call where clang would otherwise call sin and cos
 * apart (gcc fuses the pair itself); glibc's sincos gives sin's and cos's results. */
static inline void sincos_libm(double x, double *s, double *c)
{
#if defined(__clang__) && defined(__GLIBC__)
    __builtin_sincos(x, s, c);
#else
    *s = sin(x);
    *c = cos(x);
#endif
}

/* sin y and cos y: the inline kernel where it holds (|y| <= 0.8), else libm */
static inline void sincos_any(double y, double *s, double *c)
{
    if (fabs(y) <= 0.8) {
        sincos_short(y, s, c);
    } else {
        sincos_libm(y, s, c);
    }
}
/* tan y: sin/cos of the inline kernel where it holds (|y| <= 0.8), else libm */
static inline double tan_any(double y)
{
    double s, c;
    if (!(fabs(y) <= 0.8)) return tan(y);
    sincos_short(y, &s, &c);
    return s / c;
}
/* sin x and cos x for |x| <= 1e5 (else libm): x = k pi/2 + r with pi/2 in three parts of
 * 33 bits (fdlibm's pio2_1..3: k pi/2 exact in each part for |k| < 2^20), |r| <= pi/4 + tiny,
 * sincos_short(r), then the quadrant k mod 4. */
static inline void sincos_reduced(double x, double *s, double *c)
{
    const double two_over_pi = 6.36619772367581382433e-01;
    const double pio2_1 = 1.57079632673412561417e+00, pio2_2 = 6.07710050630396597660e-11;
    const double pio2_3 = 2.02226624871116645580e-21;
    const double shifter = 6755399441055744.0;
    double kd, r, sr, cr;
    int q;
    if (!(fabs(x) <= 1e5)) { sincos_libm(x, s, c); return; }
    kd = (x * two_over_pi + shifter) - shifter;
    r = ((x - kd * pio2_1) - kd * pio2_2) - kd * pio2_3;
    sincos_short(r, &sr, &cr);
    q = (int)((long long)kd & 3);
    switch (q) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
}
/* Runge-Kutta-Gill step for y' = f(t, y), n <= RKG_MAX_DIM equations (docs/model.md section 8). */
#define RKG_MAX_DIM 16
typedef void (*OdeFn)(double t, const double *y, double *dydt, void *ctx);
void rk_gill_step(OdeFn f, void *ctx, double t, double h, int n, double *y);

#endif
