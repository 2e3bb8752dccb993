/* stickslip plot layer: a figure shown in the terminal.  The encoders of the
 * three image protocols terminals speak, into escape sequences held in a
 * growing string (nothing here writes to a terminal or asks it anything):
 *
 *   kitty   the kitty graphics protocol: the PNG itself (f=100), transmitted
 *           and displayed at once (a=T), base64 in chunks of 4096 bytes,
 *           responses suppressed (q=2), sized in cells when given;
 *   iterm   iTerm2's inline images (OSC 1337 File=, inline=1): the PNG in
 *           base64, sized in pixels (also WezTerm, mintty, Konsole);
 *   sixel   DEC sixel graphics (xterm -ti vt340, mlterm, foot, WezTerm):
 *           pixels in bands of six rows, at most 256 colours chosen by
 *           popularity from the image, each pixel its nearest colour, runs
 *           compressed.
 *
 * The figure is the same rendering as the files' (ss_figure_encode for PNG,
 * ss_figure_render_image for the sixel's pixels). */
#ifndef STICKSLIP_TERMIMG_H
#define STICKSLIP_TERMIMG_H

#include <stddef.h>

#include "stickslip/base.h"

enum { SS_TERMIMG_NONE = 0, SS_TERMIMG_KITTY, SS_TERMIMG_ITERM, SS_TERMIMG_SIXEL };

/* Appends base64 (RFC 4648, with padding) of data to out. */
void ss_base64(const unsigned char *data, size_t len, ss_sbuf *out);

/* The kitty sequence for a PNG; cols and rows (0: the image's own size) the
 * cells it covers. */
void ss_termimg_kitty(const unsigned char *png, size_t len, int cols, int rows, ss_sbuf *out);
/* The iTerm2 sequence for a PNG of w x h pixels. */
void ss_termimg_iterm(const unsigned char *png, size_t len, int w, int h, ss_sbuf *out);

/* The sixel sequence for w x h pixels, row r at pixels + r * stride, each
 * pixel 4 bytes in cairo's ARGB32/RGB24 order of this machine (blue, green,
 * red, unused on a little-endian one: read as a native uint32 0x00RRGGBB).
 * colors: the palette's size, 2..256 (256 when 0).  SS_ENOMEM or SS_OK. */
int ss_termimg_sixel(const unsigned char *pixels, int w, int h, int stride, int colors,
                     ss_sbuf *out, ss_error *err);

/* The figure in protocol proto (SS_TERMIMG_KITTY, _ITERM or _SIXEL), w x h
 * pixels at dpi, rendered by the same code as the files (ss_figure_encode's
 * PNG for kitty and iTerm2, ss_figure_render_image's pixels for sixel, on
 * white); cols x rows the cells kitty scales it to (0: its own size), colors
 * the sixel palette (0: 256).  SS_OK, or the renderer's error (SS_EINTR when
 * the figure's stop flag was set) with nothing appended. */
struct ss_figure;
int ss_figure_termimg(struct ss_figure *fig, int proto, int w, int h, double dpi, int cols,
                      int rows, int colors, ss_sbuf *out, ss_error *err);

#endif
