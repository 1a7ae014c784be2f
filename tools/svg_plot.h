/* The CLI's one SVG writer: a canvas with a theme, plot frames (an area on the canvas and the data
 * window it shows), nice ticks, grids and axes with labels, polylines, bands, dots, text and legend
 * entries. `gltfanim plot` and `gltfanim demo` draw with it. Everything is written as SVG 1.1 text to a
 * FILE; text is XML-escaped. */
#ifndef GA_SVG_PLOT_H
#define GA_SVG_PLOT_H

#include <stddef.h>
#include <stdio.h>

enum { SVG_SERIES_COLORS = 10 };

typedef struct svg_theme {
    const char* name;                      /* "light" / "dark" */
    const char* background;                /* canvas fill */
    const char* text;                      /* titles, labels */
    const char* muted;                     /* tick labels, notes */
    const char* grid;                      /* grid lines */
    const char* axis;                      /* axis lines, frames */
    const char* series[SVG_SERIES_COLORS]; /* x, y, z, w, then more: curve colours */
} svg_theme;

const svg_theme* svg_theme_light(void);
const svg_theme* svg_theme_dark(void);

typedef struct svg_canvas {
    FILE* out;
    const svg_theme* theme;
    double width, height;
} svg_canvas;

/* The XML prolog, the <svg> element (width x height px), its <title> and the background. */
void svg_begin(svg_canvas* canvas, FILE* out, const svg_theme* theme, double width, double height, const char* title);
void svg_end(const svg_canvas* canvas);

/* text[0..length) as XML character data: & < > " escaped, control characters (not allowed in XML 1.0)
 * as '?'. */
void svg_escape(FILE* out, const char* text, size_t length);

/* How text is drawn. Zero fields: 12 px, start anchor, the theme's text colour, normal weight. */
typedef struct svg_font {
    double size;
    const char* anchor; /* "start", "middle", "end" */
    const char* color;
    int bold;
    double rotate; /* degrees about (x, y) */
} svg_font;
void svg_text(const svg_canvas* canvas, double x, double y, const svg_font* font, const char* text);

/* How lines are drawn. Zero fields: the theme's text colour, 1.5 px, solid, opaque, butt caps. */
typedef struct svg_stroke {
    const char* color;
    double width;
    const char* dash; /* stroke-dasharray, e.g. "6 4"; NULL = solid */
    double opacity;   /* 0 = 1 */
    int round;        /* round caps and joins */
} svg_stroke;

void svg_line(const svg_canvas* canvas, double x1, double y1, double x2, double y2, const svg_stroke* stroke);

/* A plot frame: the area on the canvas and the data window shown there (y up). */
typedef struct svg_frame {
    double left, top, width, height; /* canvas pixels */
    double x0, x1, y0, y1;           /* data window */
} svg_frame;

double svg_frame_x(const svg_frame* frame, double x);
double svg_frame_y(const svg_frame* frame, double y);
/* One scale for both axes (a map view): the area shrinks along one axis, centred, until its aspect
 * matches the window's. */
void svg_frame_fit_area(svg_frame* frame);

/* A "nice" tick step (1, 2 or 5 x 10^k) giving at most about max_ticks intervals over `range`. */
double svg_nice_step(double range, int max_ticks);
/* Widens [*lo, *hi] to multiples of a nice step (returned in *step); an empty range grows around its
 * value. */
void svg_nice_window(double* lo, double* hi, int max_ticks, double* step);

/* Grid lines every x_step / y_step (0: none) inside the frame, then the frame's border. */
void svg_grid(const svg_canvas* canvas, const svg_frame* frame, double x_step, double y_step);
/* Tick labels every x_step / y_step (0: none) below and left of the frame, and axis titles (may be
 * NULL). Labels print with %g. */
void svg_axes(const svg_canvas* canvas, const svg_frame* frame, double x_step, double y_step, const char* x_title,
              const char* y_title);

/* A polyline through (xs[i], ys[i]), data coordinates, i < count; non-finite points break the line. */
void svg_polyline(const svg_canvas* canvas, const svg_frame* frame, const double* xs, const double* ys, size_t count,
                  const svg_stroke* stroke);
/* The same line as a <path> (for highlights drawn under or over curves). */
void svg_path(const svg_canvas* canvas, const svg_frame* frame, const double* xs, const double* ys, size_t count,
              const svg_stroke* stroke);
/* The filled area between lo[i] and hi[i] over xs[i] (an error band). */
void svg_band(const svg_canvas* canvas, const svg_frame* frame, const double* xs, const double* lo, const double* hi,
              size_t count, const char* color, double opacity);
/* Dots of `radius` px at (xs[i], ys[i]); `outline` (may be NULL) strokes them (key markers). */
void svg_dots(const svg_canvas* canvas, const svg_frame* frame, const double* xs, const double* ys, size_t count,
              const char* color, double radius, const char* outline);

/* A legend entry at (x, y): a 22 px line sample in `stroke`, the label (bold when `detail` is given) and
 * the detail below it in the muted colour. Returns the entry's height in px. */
double svg_legend_entry(const svg_canvas* canvas, double x, double y, const svg_stroke* stroke, const char* label,
                        const char* detail);

#endif
