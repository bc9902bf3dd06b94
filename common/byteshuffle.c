/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * byteshuffle.c - 4-byte shuffle and unshuffle (see byteshuffle.h).
 *
 * The SSE2 paths are byte transposes of 16 elements: three rounds of
 * unpack instructions move each byte to its plane.  The scalar loops do
 * the tails and non-x86 hosts, and are the reference the tests compare
 * the vector paths against.
 *
 * Not HDF5's own shuffle filter: it runs only inside H5Dwrite's filter
 * pipeline, one chunk at a time on the calling thread, while the run
 * file's chunks are packed on worker threads and written raw with
 * H5Dwrite_chunk (formats/chunkpack.c).
 */
#include "byteshuffle.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

static void shuffle4_scalar(const uint8_t *in, size_t n, size_t from, uint8_t *out)
{
	for (size_t i = from; i < n; i++)
		for (int b = 0; b < 4; b++)
			out[b * n + i] = in[4 * i + b];
}

void shuffle4(const uint8_t *in, size_t n, uint8_t *out)
{
	size_t i = 0;
#ifdef __SSE2__
	for (; i + 16 <= n; i += 16) {
		const __m128i *p = (const __m128i *)(in + 4 * i);
		__m128i a0 = _mm_loadu_si128(p), a1 = _mm_loadu_si128(p + 1);
		__m128i a2 = _mm_loadu_si128(p + 2), a3 = _mm_loadu_si128(p + 3);
		/* elements (0,4) (1,5) (2,6) (3,7) ... byte-interleaved */
		__m128i t0 = _mm_unpacklo_epi8(a0, a1), t1 = _mm_unpackhi_epi8(a0, a1);
		__m128i t2 = _mm_unpacklo_epi8(a2, a3), t3 = _mm_unpackhi_epi8(a2, a3);
		__m128i u0 = _mm_unpacklo_epi8(t0, t1), u1 = _mm_unpackhi_epi8(t0, t1);
		__m128i u2 = _mm_unpacklo_epi8(t2, t3), u3 = _mm_unpackhi_epi8(t2, t3);
		/* now planes 0|1 and 2|3 of elements 0-7 and of 8-15 */
		__m128i v0 = _mm_unpacklo_epi8(u0, u1), v1 = _mm_unpackhi_epi8(u0, u1);
		__m128i v2 = _mm_unpacklo_epi8(u2, u3), v3 = _mm_unpackhi_epi8(u2, u3);
		_mm_storeu_si128((__m128i *)(out + i), _mm_unpacklo_epi64(v0, v2));
		_mm_storeu_si128((__m128i *)(out + n + i), _mm_unpackhi_epi64(v0, v2));
		_mm_storeu_si128((__m128i *)(out + 2 * n + i), _mm_unpacklo_epi64(v1, v3));
		_mm_storeu_si128((__m128i *)(out + 3 * n + i), _mm_unpackhi_epi64(v1, v3));
	}
#endif
	shuffle4_scalar(in, n, i, out);
}

void unshuffle4_le32(const uint8_t *in, size_t n, int32_t *out)
{
	size_t i = 0;
#ifdef __SSE2__
	for (; i + 16 <= n; i += 16) {
		__m128i p0 = _mm_loadu_si128((const __m128i *)(in + i));
		__m128i p1 = _mm_loadu_si128((const __m128i *)(in + n + i));
		__m128i p2 = _mm_loadu_si128((const __m128i *)(in + 2 * n + i));
		__m128i p3 = _mm_loadu_si128((const __m128i *)(in + 3 * n + i));
		/* bytes 0,1 and 2,3 of each element side by side */
		__m128i w0 = _mm_unpacklo_epi8(p0, p1), w1 = _mm_unpackhi_epi8(p0, p1);
		__m128i w2 = _mm_unpacklo_epi8(p2, p3), w3 = _mm_unpackhi_epi8(p2, p3);
		__m128i *o = (__m128i *)(out + i);
		_mm_storeu_si128(o, _mm_unpacklo_epi16(w0, w2));
		_mm_storeu_si128(o + 1, _mm_unpackhi_epi16(w0, w2));
		_mm_storeu_si128(o + 2, _mm_unpacklo_epi16(w1, w3));
		_mm_storeu_si128(o + 3, _mm_unpackhi_epi16(w1, w3));
	}
#endif
	for (; i < n; i++)
		out[i] = (int32_t)((uint32_t)in[i] | (uint32_t)in[n + i] << 8 |
				   (uint32_t)in[2 * n + i] << 16 | (uint32_t)in[3 * n + i] << 24);
}
