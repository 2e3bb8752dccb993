/* Private to the sweep files of the io library (src/io/io_sweepfile*.c). */
#ifndef STICKSLIP_IO_SWEEPFILE_IMPL_H
#define STICKSLIP_IO_SWEEPFILE_IMPL_H

#include "stickslip/sweepfile.h"

/* The head of a point in the JSON, of ss_sweep_row records (io_sweepfile.c). */
extern const ss_emit_field ssi_sweep_point_json[];
extern const size_t ssi_sweep_point_json_n;

#endif
