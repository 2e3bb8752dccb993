/* The friction laws of the model layer (not public API): each law file
 * defines one ss_law; model_friction.c lists them in choice order. */
#ifndef STICKSLIP_MODEL_LAWS_H
#define STICKSLIP_MODEL_LAWS_H

#include "stickslip/model.h"

extern const ss_law ssm_law_paper;
extern const ss_law ssm_law_polach;
extern const ss_law ssm_law_table;

#endif
