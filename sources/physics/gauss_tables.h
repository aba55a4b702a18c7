/* Packed Gauss-Legendre tables (generated into gauss_tables.c by scripts/gen_gauss_tables.py).
 * The rule with n nodes occupies entries gl_table_offset[n-1] .. gl_table_offset[n]-1. */
#ifndef GAUSS_TABLES_H
#define GAUSS_TABLES_H

#include "numerics.h"

extern const int gl_table_offset[GL_MAX_NODES + 1];
extern const double gl_table_x[];
extern const double gl_table_w[];

#endif
