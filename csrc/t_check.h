/*
 * t_check.h - the checks the C validation programs (t_*.c) share: each
 * program includes this once, calls vvd/viv for every check and ends with
 * t_summary.  A check that fails prints what it wanted and what it got;
 * with any argument on the command line the passing ones print too.
 */
#ifndef T_CHECK_H
#define T_CHECK_H
#include <stdio.h>
#include <math.h>

static int verbose = 0, nfail = 0, ncheck = 0;

/* val within dval of valok (a NaN fails) */
static void vvd(double val, double valok, double dval, const char *func, const char *test)
{
    double a = val - valok;
    ncheck++;
    if (!(fabs(a) <= dval)) {
        nfail++;
        printf("%s failed: %s want %.17g got %.17g (|diff| %.3g > %.3g)\n", func, test, valok, val,
               fabs(a), dval);
    } else if (verbose) {
        printf("%s passed: %s want %.17g got %.17g\n", func, test, valok, val);
    }
}

static void viv(int ival, int ivalok, const char *func, const char *test)
{
    ncheck++;
    if (ival != ivalok) {
        nfail++;
        printf("%s failed: %s want %d got %d\n", func, test, ivalok, ival);
    } else if (verbose) {
        printf("%s passed: %s want %d\n", func, test, ivalok);
    }
}

/* the program's last line and its exit status */
static int t_summary(const char *program)
{
    if (nfail) {
        printf("%s validation failed: %d of %d checks\n", program, nfail, ncheck);
        return 1;
    }
    printf("%s validation successful (%d checks)\n", program, ncheck);
    return 0;
}

#endif
