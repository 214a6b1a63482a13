/* cp_csv.h: one text field of a CSV row (RFC 4180), for the vehicle ids a run writes. */
#ifndef CP_CSV_H
#define CP_CSV_H

#include <stdio.h>

/* Writes s as one CSV field: as is, or in double quotes (inner quotes doubled) when it
** holds a comma, a quote or a line break (a guard: a vehicle id of a user's route file could
** hold one where SUMO's rules change; SUMO 1.15 refuses such ids itself: "Invalid flow id
** 'au,to'. Contains invalid characters"), so a row never shifts. NULL writes an empty field.
** Returns 0, or -1 when the write failed. */
int cp_csv_field(FILE *f, const char *s);

#endif
