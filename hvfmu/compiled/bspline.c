/* Tensor-product B-spline evaluation for CasADi-generated C, specialised to splines of degree 1
 * to 3 in up to four dimensions. hvfmu.compiled.library puts it in place of CasADi's generic
 * casadi_nd_boor_eval, which it keeps, renamed casadi_nd_boor_eval_generic, for other splines.
 *
 * Same arithmetic in the same order as CasADi 3.8's casadi_nd_boor_eval, casadi_de_boor and
 * casadi_tensor_ttv: the knot interval by casadi_low, the de Boor recursion with its zero-width
 * guards, and the coefficients accumulated outermost dimension first with the weights multiplied
 * in the same order, so the results are CasADi's bit for bit. What is faster: the degree is a
 * constant in each basis evaluation, so its loops unroll, and the recursion over dimensions is
 * four nested loops. */
#if defined(__GNUC__)
#define HV_INLINE static inline __attribute__((always_inline))
#else
#define HV_INLINE static inline
#endif
HV_INLINE void hv_de_boor(casadi_real x, const casadi_real* knots, casadi_int degree,
                              casadi_real* boor) {
  casadi_int d, i, n_knots = 2 * degree + 2;
  for (d = 1; d < degree + 1; ++d) {
    for (i = 0; i < n_knots - d - 1; ++i) {
      casadi_real b, bottom;
      b = 0;
      bottom = knots[i + d] - knots[i];
      if (bottom) b = (x - knots[i]) * boor[i] / bottom;
      bottom = knots[i + d + 1] - knots[i + 1];
      if (bottom) b += (knots[i + d + 1] - x) * boor[i + 1] / bottom;
      boor[i] = b;
    }
  }
}

/* One dimension's basis: the first coefficient index; boor[0..degree] the basis values. */
HV_INLINE casadi_int hv_basis(casadi_real x, const casadi_real* knots, casadi_int n_knots,
                                  casadi_int degree, casadi_int lookup_mode, casadi_real* boor) {
  casadi_int n_b, L, start, i;
  n_b = n_knots - degree - 1;
  L = casadi_low(x, knots + degree, n_knots - 2 * degree, lookup_mode);
  start = L;
  if (start > n_b - degree - 1) start = n_b - degree - 1;
  for (i = 0; i < 2 * degree + 1; ++i) boor[i] = 0;
  if (x >= knots[0] && x <= knots[n_knots - 1]) {
    if (x == knots[1]) {
      for (i = 0; i < degree + 1; ++i) boor[i] = 1.0;
    } else if (x == knots[n_knots - 1]) {
      boor[degree] = 1;
    } else if (knots[L + degree] == x && knots[L + degree - 1] < x) {
      boor[degree - 1] = 1;
    } else {
      boor[degree] = 1;
    }
  }
  hv_de_boor(x, knots + start, degree, boor);
  return start;
}

/* casadi_tensor_ttv's accumulation: the last dimension outermost, weight 1.0 times each basis
 * value in turn, dimension 0 innermost with its coefficients contiguous (stride m). Missing
 * dimensions loop once with weight 1.0 at offset 0 (x * 1.0 == x: the products are unchanged).
 * The sums run in locals (registers), in the same order, and are stored once at the end. */
HV_INLINE void hv_contract(casadi_real* ret, casadi_int m, casadi_int n_dims,
                               const casadi_int* n, const casadi_int* start,
                               const casadi_int* stride, casadi_real basis[4][7],
                               const casadi_real* c) {
  casadi_int i0, i1, i2, i3, j;
  casadi_real acc[8];
  for (j = 0; j < m; ++j) acc[j] = ret[j];
  for (i3 = 0; i3 < n[3]; ++i3) {
    casadi_real w3 = n_dims > 3 ? 1.0 * basis[3][i3] : 1.0;
    const casadi_real* c3 = c + (start[3] + i3) * stride[3];
    for (i2 = 0; i2 < n[2]; ++i2) {
      casadi_real w2 = n_dims > 2 ? (n_dims > 3 ? w3 * basis[2][i2] : 1.0 * basis[2][i2]) : 1.0;
      const casadi_real* c2 = c3 + (start[2] + i2) * stride[2];
      for (i1 = 0; i1 < n[1]; ++i1) {
        casadi_real w1 = n_dims > 1 ? (n_dims > 2 ? w2 * basis[1][i1] : 1.0 * basis[1][i1]) : 1.0;
        const casadi_real* c1 = c2 + (start[1] + i1) * stride[1] + start[0] * m;
        for (i0 = 0; i0 < n[0]; ++i0) {
          casadi_real w0 = n_dims > 1 ? w1 * basis[0][i0] : 1.0 * basis[0][i0];
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 8
#endif
          for (j = 0; j < m; ++j) acc[j] += w0 * c1[i0 * m + j];
        }
      }
    }
  }
  for (j = 0; j < m; ++j) ret[j] = acc[j];
}

void casadi_nd_boor_eval(casadi_real* ret, casadi_int n_dims, const casadi_real* all_knots,
                         const casadi_int* offset, const casadi_int* all_degree,
                         const casadi_int* strides, const casadi_real* c, casadi_int m,
                         const casadi_real* all_x, const casadi_int* lookup_mode, casadi_int* iw,
                         casadi_real* w) {
  casadi_int k, i0, i1, i2, i3, n[4] = {1, 1, 1, 1}, start[4] = {0, 0, 0, 0};
  casadi_int stride[4] = {0, 0, 0, 0};
  casadi_real basis[4][7] = {{1.0}, {1.0}, {1.0}, {1.0}};
  if (n_dims < 1 || n_dims > 4) {
    casadi_nd_boor_eval_generic(ret, n_dims, all_knots, offset, all_degree, strides, c, m,
                                all_x, lookup_mode, iw, w);
    return;
  }
  for (k = 0; k < n_dims; ++k) {
    if (all_degree[k] < 1 || all_degree[k] > 3) {
      casadi_nd_boor_eval_generic(ret, n_dims, all_knots, offset, all_degree, strides, c, m,
                                  all_x, lookup_mode, iw, w);
      return;
    }
  }
  for (k = 0; k < n_dims; ++k) {
    const casadi_real* knots = all_knots + offset[k];
    casadi_int n_knots = offset[k + 1] - offset[k];
    switch (all_degree[k]) {  /* a constant degree per case: the loops unroll */
      case 3: start[k] = hv_basis(all_x[k], knots, n_knots, 3, lookup_mode[k], basis[k]); break;
      case 2: start[k] = hv_basis(all_x[k], knots, n_knots, 2, lookup_mode[k], basis[k]); break;
      default: start[k] = hv_basis(all_x[k], knots, n_knots, 1, lookup_mode[k], basis[k]);
    }
    n[k] = all_degree[k] + 1;
    stride[k] = strides[k];
  }
  switch (m) {  /* a constant output size per case: the sums stay in registers */
    case 6: hv_contract(ret, 6, n_dims, n, start, stride, basis, c); break;
    case 3: hv_contract(ret, 3, n_dims, n, start, stride, basis, c); break;
    case 1: hv_contract(ret, 1, n_dims, n, start, stride, basis, c); break;
    default:
      if (m <= 8) {
        hv_contract(ret, m, n_dims, n, start, stride, basis, c);
      } else {
        casadi_nd_boor_eval_generic(ret, n_dims, all_knots, offset, all_degree, strides, c, m,
                                    all_x, lookup_mode, iw, w);
      }
  }
}
