/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * identhtml.h - the report's sections on the model meeting the
 * measurement (issue 14), rendered from report/reportident.h's results.
 */
#ifndef DL_IDENTHTML_H
#define DL_IDENTHTML_H

#include <stdio.h>
#include "report.h"

/* "Identified dither torques" and "Predicted beside measured" for a
 * report whose two models both identified (r->m[s].ident without a
 * note). */
void rpt_ident_html(FILE *f, const struct report *r);

#endif
