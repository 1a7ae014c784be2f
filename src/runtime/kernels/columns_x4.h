/* World-pass building blocks on 4-lane (128-bit) vectors for the SSE2 kernels (the AVX2 file has its
 * own, two columns per 256-bit vector).
 *
 * Each slot's world matrix is its parent's times its local matrix, one column per vector. Each
 * product waits for its parent's, so chains are latency-bound. Level order (rig.c) makes the products
 * of one level independent of each other; where a slot still is the child of the slot just before,
 * the parent comes from registers (no store-to-load round trip). The w row is masked only in what is
 * stored (the x, y, z lanes of a product never read the w lanes of its inputs), so the chain from a
 * parent to its child is one multiply and two adds. */
#ifndef GA_KERNELS_COLUMNS_X4_H
#define GA_KERNELS_COLUMNS_X4_H

#include "runtime/anim_math.h"

#include <emmintrin.h>

typedef struct ga__columns {
    __m128 c0, c1, c2, c3;
} ga__columns;

/* parent x local, local entry e (the ga__trs_to_affine12 order) at m[e * stride]; w lanes unmasked. */
GA__ALWAYS_INLINE ga__columns ga__columns_mul(ga__columns p, const float* m, size_t stride) {
#define GA__TERM(column, e) _mm_mul_ps(p.column, _mm_set1_ps(m[(e)*stride]))
    ga__columns r;
    r.c0 = _mm_add_ps(_mm_add_ps(GA__TERM(c0, 0), GA__TERM(c1, 1)), GA__TERM(c2, 2));
    r.c1 = _mm_add_ps(_mm_add_ps(GA__TERM(c0, 3), GA__TERM(c1, 4)), GA__TERM(c2, 5));
    r.c2 = _mm_add_ps(_mm_add_ps(GA__TERM(c0, 6), GA__TERM(c1, 7)), GA__TERM(c2, 8));
    r.c3 = _mm_add_ps(_mm_add_ps(GA__TERM(c0, 9), GA__TERM(c1, 10)), _mm_add_ps(GA__TERM(c2, 11), p.c3));
#undef GA__TERM
    return r;
}

/* The local matrix itself (a root slot: rare). */
GA__ALWAYS_INLINE ga__columns ga__columns_local(const float* m, size_t stride) {
    ga__columns r;
    r.c0 = _mm_setr_ps(m[0], m[stride], m[2 * stride], 0.0f);
    r.c1 = _mm_setr_ps(m[3 * stride], m[4 * stride], m[5 * stride], 0.0f);
    r.c2 = _mm_setr_ps(m[6 * stride], m[7 * stride], m[8 * stride], 0.0f);
    r.c3 = _mm_setr_ps(m[9 * stride], m[10 * stride], m[11 * stride], 1.0f);
    return r;
}

GA__ALWAYS_INLINE ga__columns ga__columns_load(const float* m) {
    ga__columns r;
    r.c0 = _mm_loadu_ps(m);
    r.c1 = _mm_loadu_ps(m + 4);
    r.c2 = _mm_loadu_ps(m + 8);
    r.c3 = _mm_loadu_ps(m + 12);
    return r;
}

/* Stores with the last row forced to 0 0 0 1. */
GA__ALWAYS_INLINE void ga__columns_store(ga__columns c, float* out) {
    const __m128 xyz = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1)), w_one = _mm_set_ps(1.0f, 0.0f, 0.0f, 0.0f);
    _mm_storeu_ps(out, _mm_and_ps(c.c0, xyz));
    _mm_storeu_ps(out + 4, _mm_and_ps(c.c1, xyz));
    _mm_storeu_ps(out + 8, _mm_and_ps(c.c2, xyz));
    _mm_storeu_ps(out + 12, _mm_or_ps(_mm_and_ps(c.c3, xyz), w_one));
}

/* World of `slot` from its local entries; `previous` holds the world of slot - 1 and is replaced. */
GA__ALWAYS_INLINE void ga__world_slot(ga__columns* previous, const float* m, size_t stride, uint32_t slot,
                                      int32_t parent, float* out) {
    ga__columns world;
    if (parent < 0) {
        world = ga__columns_local(m, stride);
    } else {
        const ga__columns p = parent == (int32_t)slot - 1 ? *previous : ga__columns_load(out + 16 * (size_t)parent);
        world = ga__columns_mul(p, m, stride);
    }
    ga__columns_store(world, out + 16 * (size_t)slot);
    *previous = world;
}

#endif /* GA_KERNELS_COLUMNS_X4_H */
