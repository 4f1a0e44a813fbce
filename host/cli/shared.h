/* shared.h: the CLI's and glint-bench's common helpers (shared.c). */
#ifndef GLINT_CLI_SHARED_H
#define GLINT_CLI_SHARED_H
#include <stddef.h>
#include <stdio.h>

/* s as a JSON string, quoted: escapes, and U+FFFD for bytes that are not
 * well-formed UTF-8, so that the output is always valid JSON. */
void json_string(FILE *f, const char *s);
/* The median of v[0..n) (sorts v); NAN when n == 0. */
double median(double *v, size_t n);
/* A finite number in [lo, hi] (the whole string). */
int parse_double(const char *s, double lo, double hi, double *out);

#endif
