/* The C interface from C: the README's water point, a sweep over H, no
 * limit, and a refused point. Exits 0 when every check holds and prints
 * what failed otherwise. */
#include "dtcheck.h"

#include <math.h>
#include <stdio.h>

#define N 1000

static int failures = 0;

static void check(int ok, const char *what) {
    if (!ok) {
        fprintf(stderr, "FAILED: %s\n", what);
        failures++;
    }
}

int main(void) {
    static double a[N], b[N], c[N], h[N], sigma[N], nu[N], eta[N], rho[N];
    static double f64[N], correct[N];
    for (int i = 0; i < N; i++) {
        a[i] = 0.5;
        b[i] = 0.5;
        c[i] = 4.0;
        h[i] = 1e-3 * (1.0 + i) / 10.0; /* h[9] = 1e-3 */
        sigma[i] = 0.0728;
        nu[i] = 2.0;
        eta[i] = 1e-3;
        rho[i] = 998.2;
    }
    h[9] = 1e-3;
    sigma[N - 1] = 0.0; /* no surface tension: no limit */
    const double *cols[8] = {a, b, c, h, sigma, nu, eta, rho};

    check(dtcheck_dt_f64(cols, f64, N) == DTCHECK_OK, "dtcheck_dt_f64 returns DTCHECK_OK");
    check(dtcheck_dt_correct(cols, correct, N) == DTCHECK_OK,
          "dtcheck_dt_correct returns DTCHECK_OK");
    /* dtcheck eval A=0.5 B=0.5 C=4 H=1e-3 sigma=0.0728 nu=2 eta=1e-3 rho=998.2 --arith correct */
    check(correct[9] == 0.0013126147641194415, "the water point is correctly rounded");
    check(fabs(f64[9] - correct[9]) <= nextafter(correct[9], 1.0) - correct[9],
          "f64 is within one ulp of correct");
    int increasing = 1;
    for (int i = 1; i < N - 1; i++) {
        double bb = 0.5 * 0.5 * 4.0 * 1e-3 * h[i] / (0.0728 * 2.0);
        double cc = 0.5 * 0.5 * 998.2 * h[i] * h[i] * h[i] / (0.0728 * 2.0);
        double naive = bb / 2.0 + sqrt(bb * bb / 4.0 + cc);
        if (fabs(correct[i] - naive) > 4.0 * (nextafter(naive, INFINITY) - naive)) {
            fprintf(stderr, "point %d: %.17g against the formula's %.17g\n", i, correct[i], naive);
            failures++;
        }
        increasing &= correct[i] > correct[i - 1];
    }
    check(increasing, "dt grows with H");
    check(isinf(f64[N - 1]) && isinf(correct[N - 1]), "sigma = 0 gives INFINITY");

    check(dtcheck_first_invalid(cols, N) == N, "every point is valid");
    h[700] = -1.0;
    check(dtcheck_dt_f64(cols, f64, N) == DTCHECK_INVALID, "a negative H is refused");
    check(dtcheck_dt_correct(cols, correct, N) == DTCHECK_INVALID,
          "a negative H is refused (correct)");
    check(dtcheck_first_invalid(cols, N) == 700, "the refused point is named");
    nu[0] = 3.0;
    check(dtcheck_first_invalid(cols, N) == 0, "nu = 3 is refused");
    check(dtcheck_dt_f64(NULL, f64, N) == DTCHECK_NULL, "a null cols is refused");
    check(dtcheck_dt_f64(cols, NULL, N) == DTCHECK_NULL, "a null out is refused");
    check(dtcheck_dt_f64(cols, NULL, 0) == DTCHECK_OK, "no points is fine");

    if (failures == 0) {
        printf("all C checks passed\n");
        return 0;
    }
    return 1;
}
