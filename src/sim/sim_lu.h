/* Small dense LU with partial pivoting (sim_lu.c). */
#ifndef SS_LU_H
#define SS_LU_H

/* Factors the n x n row-major a in place; 1 if it is singular. */
int ss_lu_factor(double *a, int n, int *piv);
/* Solves with the factors, x holding the right-hand side on entry. */
void ss_lu_solve(const double *a, int n, const int *piv, double *x);

#endif
