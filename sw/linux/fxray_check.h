/* SPDX-License-Identifier: (GPL-2.0 WITH Linux-syscall-note) OR Apache-2.0 */
/*
 * The scene-word check, one copy for the kernel module (sw/linux/fxray.c) and libfxray (sw/libfxray/fxray.c):
 * every word within the range fxray_uapi.h gives it (generated from fxray.csrmap and fxray.scene's limits), and
 * 3 * RES_W == 4 * RES_H.
 */
#ifndef FXRAY_CHECK_H
#define FXRAY_CHECK_H

#include "fxray_uapi.h"

struct fxray_word_rule {
	__u16 off;
	__u8 width;
	__u8 is_signed;
	__s32 lo;
	__s32 hi;
};

#define FXRAY_RULE_(name, off, width, sgn, lo, hi) { off, width, sgn, lo, hi },
static const struct fxray_word_rule fxray_word_rules[FXRAY_SCENE_NWORDS] = {
	FXRAY_SCENE_WORDS(FXRAY_RULE_)
};
#undef FXRAY_RULE_

/* -1 if every word is accepted, else the index of the first refused word (FXRAY_W_RES_W if 3 W != 4 H). */
static inline int fxray_scene_bad_word(const __u32 *w)
{
	unsigned int i;

	for (i = 0; i < FXRAY_SCENE_NWORDS; i++) {
		const struct fxray_word_rule *r = &fxray_word_rules[i];

		if (r->is_signed) {
			__s32 v = (__s32)w[i];

			if (v < r->lo || v > r->hi)
				return (int)i;
		} else if (w[i] < (__u32)r->lo || w[i] > (__u32)r->hi) {
			return (int)i;
		}
	}
	if (3u * w[FXRAY_W_RES_W] != 4u * w[FXRAY_W_RES_H])
		return FXRAY_W_RES_W;
	return -1;
}

#endif /* FXRAY_CHECK_H */
